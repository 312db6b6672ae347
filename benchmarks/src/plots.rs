//! The figures (plotters): a cactus plot and coverage and quality over time, each as
//! SVG and PNG.

use crate::output::Summary;
use crate::score::curves;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// One line of a figure.
struct Series {
    name: String,
    points: Vec<(f64, f64)>,
}

/// A figure: log-scale x or y.
struct Figure<'a> {
    caption: &'a str,
    x_label: &'a str,
    y_label: &'a str,
    log_x: bool,
    log_y: bool,
    series: Vec<Series>,
}

const SMALLEST_TIME: f64 = 0.001;

/// Draws the three figures; returns what could not be drawn.
pub fn draw_all(out: &Path, summary: &Summary, time_limit: f64) -> Vec<String> {
    let limit = time_limit.max(SMALLEST_TIME * 10.0);
    let planners = &summary.board.planners;
    let per_planner: Vec<(String, crate::score::Curves)> = planners
        .iter()
        .map(|p| (p.clone(), curves(&summary.rows, &summary.best, p)))
        .collect();
    let step = |points: &[(f64, f64)]| {
        // A step function from t = SMALLEST_TIME to the limit.
        let mut out = vec![(SMALLEST_TIME, 0.0)];
        let mut last = 0.0;
        for &(t, y) in points {
            let t = t.clamp(SMALLEST_TIME, limit);
            out.push((t, last));
            out.push((t, y));
            last = y;
        }
        out.push((limit, last));
        out
    };
    let figures = [
        (
            "cactus",
            Figure {
                caption: "Time to the first valid plan",
                x_label: "instances solved",
                y_label: "seconds",
                log_x: false,
                log_y: true,
                series: per_planner
                    .iter()
                    .map(|(p, c)| Series {
                        name: p.clone(),
                        points: c
                            .first_plan_times
                            .iter()
                            .enumerate()
                            .map(|(i, t)| ((i + 1) as f64, t.clamp(SMALLEST_TIME, limit)))
                            .collect(),
                    })
                    .collect(),
            },
        ),
        (
            "coverage-over-time",
            Figure {
                caption: "Coverage over time",
                x_label: "seconds",
                y_label: "instances with a valid plan",
                log_x: true,
                log_y: false,
                series: per_planner
                    .iter()
                    .map(|(p, c)| Series {
                        name: p.clone(),
                        points: step(&c.coverage),
                    })
                    .collect(),
            },
        ),
        (
            "quality-over-time",
            Figure {
                caption: "Quality over time (anytime)",
                x_label: "seconds",
                y_label: "summed IPC quality",
                log_x: true,
                log_y: false,
                series: per_planner
                    .iter()
                    .map(|(p, c)| Series {
                        name: p.clone(),
                        points: step(&c.quality),
                    })
                    .collect(),
            },
        ),
    ];
    let mut errors = Vec::new();
    for (name, figure) in &figures {
        let svg = out.join(format!("{name}.svg"));
        let png = out.join(format!("{name}.png"));
        let size = (900, 560);
        if let Err(e) = draw(SVGBackend::new(&svg, size).into_drawing_area(), figure) {
            errors.push(format!("{}: {e}", svg.display()));
        }
        if let Err(e) = draw(BitMapBackend::new(&png, size).into_drawing_area(), figure) {
            errors.push(format!("{}: {e}", png.display()));
        }
    }
    errors
}

fn range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return if log {
            (SMALLEST_TIME, 1.0)
        } else {
            (0.0, 1.0)
        };
    }
    if log {
        (
            lo.max(SMALLEST_TIME),
            (hi * 1.5).max(lo.max(SMALLEST_TIME) * 10.0),
        )
    } else {
        (lo.min(0.0), if hi > lo.min(0.0) { hi * 1.05 } else { 1.0 })
    }
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, fig: &Figure<'_>) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let xs = range(
        fig.series.iter().flat_map(|s| s.points.iter().map(|p| p.0)),
        fig.log_x,
    );
    let ys = range(
        fig.series.iter().flat_map(|s| s.points.iter().map(|p| p.1)),
        fig.log_y,
    );
    let mut builder = ChartBuilder::on(&root);
    builder
        .caption(fig.caption, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60);
    macro_rules! body {
        ($chart:expr) => {{
            let mut chart = $chart;
            chart
                .configure_mesh()
                .x_desc(fig.x_label)
                .y_desc(fig.y_label)
                .draw()
                .map_err(err)?;
            for (i, s) in fig.series.iter().enumerate() {
                let color = Palette99::pick(i).to_rgba();
                chart
                    .draw_series(LineSeries::new(
                        s.points.iter().copied(),
                        color.stroke_width(2),
                    ))
                    .map_err(err)?
                    .label(s.name.clone())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                    });
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .position(SeriesLabelPosition::UpperLeft)
                .draw()
                .map_err(err)?;
        }};
    }
    match (fig.log_x, fig.log_y) {
        (true, false) => body!(builder
            .build_cartesian_2d((xs.0..xs.1).log_scale(), ys.0..ys.1)
            .map_err(err)?),
        (false, true) => body!(builder
            .build_cartesian_2d(xs.0..xs.1, (ys.0..ys.1).log_scale())
            .map_err(err)?),
        (true, true) => body!(builder
            .build_cartesian_2d((xs.0..xs.1).log_scale(), (ys.0..ys.1).log_scale())
            .map_err(err)?),
        (false, false) => body!(builder
            .build_cartesian_2d(xs.0..xs.1, ys.0..ys.1)
            .map_err(err)?),
    }
    root.present().map_err(err)?;
    Ok(())
}
