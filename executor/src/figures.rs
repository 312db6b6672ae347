//! Figures (plotters), each as SVG text and PNG bytes: Fig. 11 (success per
//! route per strategy), Fig. 12 (time tracked and time of last loss against
//! journey length) and the picture of one run (`tplan sim --replay`).

use crate::mission::RunResult;
use crate::mission::{Strategy, Trace};
use crate::stats::by_route;
use crate::world::{Route, World};
use generators::geom::Point;
use generators::map::RoadClass;
use plotters::coord::Shift;
use plotters::prelude::*;

/// A figure that cannot be drawn.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    #[error("drawing failed: {0}")]
    Draw(String),
    #[error("PNG encoding failed: {0}")]
    Png(String),
    #[error("nothing to draw: {0}")]
    Empty(&'static str),
}

fn de<E: std::fmt::Debug>(e: E) -> FigureError {
    FigureError::Draw(format!("{e:?}"))
}

/// A figure as SVG and PNG.
pub struct Rendered {
    pub svg: String,
    pub png: Vec<u8>,
}

macro_rules! render_both {
    ($size:expr, $draw:ident ( $($arg:expr),* )) => {{
        let (w, h): (u32, u32) = $size;
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
            $draw(&root, $($arg),*)?;
            root.present().map_err(de)?;
        }
        let mut buf = vec![255u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            $draw(&root, $($arg),*)?;
            root.present().map_err(de)?;
        }
        let mut png = Vec::new();
        use image::ImageEncoder;
        image::codecs::png::PngEncoder::new(&mut png)
            .write_image(&buf, w, h, image::ColorType::Rgb8)
            .map_err(|e| FigureError::Png(e.to_string()))?;
        Ok(Rendered { svg, png })
    }};
}

fn colour(s: Strategy) -> RGBColor {
    match s {
        Strategy::Fixed => RGBColor(150, 150, 150),
        Strategy::Heuristic => RGBColor(230, 140, 30),
        Strategy::Hybrid => RGBColor(30, 90, 200),
    }
}

fn strategies(results: &[RunResult]) -> Vec<Strategy> {
    let mut s: Vec<Strategy> = results.iter().map(|r| r.strategy).collect();
    s.sort();
    s.dedup();
    s
}

fn route_count(results: &[RunResult]) -> usize {
    results.iter().map(|r| r.route_index + 1).max().unwrap_or(0)
}

/// Fig. 11: the share of runs tracked to the destination, per route, one bar per strategy.
pub fn fig11(results: &[RunResult]) -> Result<Rendered, FigureError> {
    if results.is_empty() {
        return Err(FigureError::Empty("no results"));
    }
    render_both!((1000, 500), draw_fig11(results))
}

fn draw_fig11<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    results: &[RunResult],
) -> Result<(), FigureError> {
    let groups = by_route(results);
    let strats = strategies(results);
    let routes = route_count(results);
    {
        root.fill(&WHITE).map_err(de)?;
        let mut chart = ChartBuilder::on(root)
            .caption(
                "Proportion of targets tracked to destination",
                ("sans-serif", 20),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0..routes as f64, 0.0..1.0)
            .map_err(de)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(routes.max(1))
            .x_label_formatter(&|x| format!("{}", x.floor() as usize + 1))
            .x_desc("route")
            .y_desc("success")
            .draw()
            .map_err(de)?;
        let width = 0.8 / strats.len().max(1) as f64;
        for (si, &s) in strats.iter().enumerate() {
            let bars: Vec<Rectangle<(f64, f64)>> = (0..routes)
                .filter_map(|r| {
                    let (_, g) = groups.get(&(s, r))?;
                    let x0 = r as f64 + 0.1 + si as f64 * width;
                    Some(Rectangle::new(
                        [(x0, 0.0), (x0 + width * 0.95, g.rate)],
                        colour(s).filled(),
                    ))
                })
                .collect();
            chart
                .draw_series(bars)
                .map_err(de)?
                .label(s.name())
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 12, y + 5)], colour(s).filled())
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .draw()
            .map_err(de)?;
        Ok(())
    }
}

/// Fig. 12: (a) mean time tracked and (b) mean time of the last loss against
/// the mean journey length, one point per route and strategy (minutes).
pub fn fig12(results: &[RunResult]) -> Result<Rendered, FigureError> {
    if results.is_empty() {
        return Err(FigureError::Empty("no results"));
    }
    render_both!((1200, 520), draw_fig12(results))
}

fn draw_fig12<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    results: &[RunResult],
) -> Result<(), FigureError> {
    let groups = by_route(results);
    let strats = strategies(results);
    let series = |s: Strategy, loss: bool| -> Vec<(f64, f64)> {
        let mut v: Vec<(f64, f64)> = groups
            .iter()
            .filter(|((st, _), _)| *st == s)
            .filter_map(|(_, (_, g))| {
                let y = if loss { g.last_loss.0 } else { g.tracked.0 };
                (g.runs > 0 && y.is_finite()).then(|| (g.journey.0 / 60.0, y / 60.0))
            })
            .collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        v
    };
    let xmax = groups
        .values()
        .map(|(_, g)| g.journey.0 / 60.0)
        .filter(|x| x.is_finite())
        .fold(1.0, f64::max)
        * 1.05;
    {
        root.fill(&WHITE).map_err(de)?;
        let panels = root.split_evenly((1, 2));
        for (pi, panel) in panels.iter().enumerate() {
            let loss = pi == 1;
            let mut chart = ChartBuilder::on(panel)
                .caption(
                    if loss {
                        "(b) time of last loss vs journey"
                    } else {
                        "(a) time tracked vs journey"
                    },
                    ("sans-serif", 18),
                )
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(50)
                .build_cartesian_2d(0.0..xmax, 0.0..xmax)
                .map_err(de)?;
            chart
                .configure_mesh()
                .x_desc("mean journey (min)")
                .y_desc(if loss {
                    "mean last loss (min)"
                } else {
                    "mean tracked (min)"
                })
                .draw()
                .map_err(de)?;
            chart
                .draw_series(LineSeries::new(
                    vec![(0.0, 0.0), (xmax, xmax)],
                    BLACK.mix(0.2).stroke_width(1),
                ))
                .map_err(de)?;
            for &s in &strats {
                let pts = series(s, loss);
                chart
                    .draw_series(LineSeries::new(pts.clone(), colour(s).stroke_width(2)))
                    .map_err(de)?
                    .label(s.name())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 14, y)], colour(s).stroke_width(2))
                    });
                chart
                    .draw_series(pts.iter().map(|&p| Circle::new(p, 4, colour(s).filled())))
                    .map_err(de)?;
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperLeft)
                .background_style(WHITE.mix(0.9))
                .border_style(BLACK)
                .draw()
                .map_err(de)?;
        }
        Ok(())
    }
}

fn checkpoint_colour(k: usize) -> HSLColor {
    HSLColor((k as f64 * 0.061).fract() * 0.85, 0.8, 0.5)
}

/// The picture of one run: roads, the target's route, the Monte Carlo
/// particles, candidate patterns (thin), patterns flown (red), the vehicle's
/// track (blue; dark while tracking) and the last known positions.
pub fn replay(
    world: &World,
    route: &Route,
    trace: &Trace,
    title: &str,
) -> Result<Rendered, FigureError> {
    let mut pts: Vec<Point> = route.points.clone();
    pts.extend(trace.samples.iter().map(|s| s.vehicle));
    for s in &trace.searches {
        pts.extend(s.flown.iter().flatten());
    }
    let Some((lo, hi)) = generators::geom::bbox(&pts) else {
        return Err(FigureError::Empty("the run has no positions"));
    };
    let pad = 3000.0;
    let (x0, x1, y0, y1) = (lo.x - pad, hi.x + pad, lo.y - pad, hi.y + pad);
    let width = 1100u32;
    let aspect = ((y1 - y0) / (x1 - x0)).clamp(0.3, 3.0);
    let height = (f64::from(width) * aspect + 60.0) as u32;
    let view = (x0, x1, y0, y1);
    render_both!(
        (width, height),
        draw_replay(world, route, trace, title, view)
    )
}

fn draw_replay<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    world: &World,
    route: &Route,
    trace: &Trace,
    title: &str,
    (x0, x1, y0, y1): (f64, f64, f64, f64),
) -> Result<(), FigureError> {
    let inside = |p: &Point| p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1;
    {
        root.fill(&WHITE).map_err(de)?;
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 18))
            .margin(10)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(de)?;
        for coast in &world.plane.coast {
            if coast.iter().any(inside) {
                chart
                    .draw_series(LineSeries::new(
                        coast.iter().map(|p| (p.x, p.y)),
                        RGBColor(120, 160, 200).stroke_width(1),
                    ))
                    .map_err(de)?;
            }
        }
        for road in &world.plane.roads {
            if !road.points.iter().any(inside) {
                continue;
            }
            let style = match road.class {
                RoadClass::Motorway => RGBColor(170, 190, 230).stroke_width(2),
                RoadClass::ARoad => RGBColor(170, 210, 180).stroke_width(1),
                RoadClass::BRoad => RGBColor(225, 205, 170).stroke_width(1),
            };
            chart
                .draw_series(LineSeries::new(
                    road.points.iter().map(|p| (p.x, p.y)),
                    style,
                ))
                .map_err(de)?;
        }
        for s in &trace.searches {
            chart
                .draw_series(
                    s.particles
                        .iter()
                        .filter(|(p, _)| inside(p))
                        .map(|(p, k)| Circle::new((p.x, p.y), 2, checkpoint_colour(*k).filled())),
                )
                .map_err(de)?;
            for c in &s.candidates {
                chart
                    .draw_series(LineSeries::new(
                        c.iter().map(|p| (p.x, p.y)),
                        RGBColor(120, 120, 120).mix(0.6).stroke_width(1),
                    ))
                    .map_err(de)?;
            }
        }
        chart
            .draw_series(LineSeries::new(
                route.points.iter().map(|p| (p.x, p.y)),
                BLACK.stroke_width(2),
            ))
            .map_err(de)?;
        for s in &trace.searches {
            for f in &s.flown {
                chart
                    .draw_series(LineSeries::new(
                        f.iter().map(|p| (p.x, p.y)),
                        RGBColor(220, 30, 30).stroke_width(2),
                    ))
                    .map_err(de)?;
            }
        }
        for w in trace.samples.windows(2) {
            let style = if w[1].tracking {
                RGBColor(20, 40, 140).stroke_width(1)
            } else {
                RGBColor(80, 140, 255).stroke_width(1)
            };
            chart
                .draw_series(LineSeries::new(
                    [
                        (w[0].vehicle.x, w[0].vehicle.y),
                        (w[1].vehicle.x, w[1].vehicle.y),
                    ],
                    style,
                ))
                .map_err(de)?;
        }
        chart
            .draw_series(trace.searches.iter().map(|s| {
                TriangleMarker::new((s.lkp.x, s.lkp.y), 7, RGBColor(200, 0, 120).filled())
            }))
            .map_err(de)?;
        let (o, d) = (
            route.points[0],
            *route.points.last().unwrap_or(&route.points[0]),
        );
        chart
            .draw_series([
                Circle::new((o.x, o.y), 6, GREEN.filled()),
                Circle::new((d.x, d.y), 6, RED.filled()),
            ])
            .map_err(de)?;
        Ok(())
    }
}
