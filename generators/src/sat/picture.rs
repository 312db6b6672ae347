//! Map pictures (Figs. 6 and 10 of the paper): terrain, roads by class, the
//! LKP and search sector, the particles of each checkpoint in its own
//! colour, the candidate patterns as their flight paths, and, given a plan,
//! the route flown with patterns drawn darker the more often they are flown.

use super::mission::Mission;
use crate::geom::Point;
use crate::map::{RoadClass, Terrain};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::collections::BTreeMap;

/// One step of a plan, as the picture needs it.
#[derive(Clone, Debug, PartialEq)]
pub struct FlownStep {
    pub action: String,
    pub args: Vec<String>,
    pub start: f64,
    pub duration: f64,
}

/// A picture that cannot be drawn.
#[derive(Debug, thiserror::Error)]
pub enum PictureError {
    #[error("drawing failed: {0}")]
    Draw(String),
    #[error("PNG encoding failed: {0}")]
    Png(String),
    #[error(
        "plan step {step} (`{action}`) names waypoint `{name}`, which the mission does not have"
    )]
    UnknownWaypoint {
        step: usize,
        action: String,
        name: String,
    },
}

fn draw_err<E: std::fmt::Debug>(e: E) -> PictureError {
    PictureError::Draw(format!("{e:?}"))
}

/// Picture width in pixels (the height follows the sector's aspect).
pub const WIDTH: u32 = 1200;

fn size(m: &Mission) -> (u32, u32) {
    let g = &m.graph.grid;
    let aspect = (g.ny as f64 / g.nx as f64).clamp(0.3, 3.0);
    (
        WIDTH,
        ((WIDTH as f64 - 260.0) * aspect + 70.0).round() as u32,
    )
}

const OBSTACLE: RGBColor = RGBColor(110, 70, 160);
const PATTERN_AREA: RGBColor = RGBColor(235, 190, 0);

fn terrain_colour(t: Terrain) -> RGBColor {
    match t {
        Terrain::Rough => RGBColor(236, 240, 220),
        Terrain::Mountainous => RGBColor(214, 196, 170),
        Terrain::Forested => RGBColor(170, 206, 160),
        Terrain::Suburban => RGBColor(212, 212, 212),
        Terrain::Urban => RGBColor(170, 170, 176),
    }
}

fn road_style(c: RoadClass) -> ShapeStyle {
    match c {
        RoadClass::Motorway => RGBColor(30, 80, 200).stroke_width(3),
        RoadClass::ARoad => RGBColor(20, 130, 60).stroke_width(2),
        RoadClass::BRoad => RGBColor(220, 130, 30).stroke_width(1),
    }
}

/// A distance for a label: kilometres from 1 km up, metres below.
fn distance_label(m: f64) -> String {
    if m >= 1000.0 {
        format!("{:.0} km", m / 1000.0)
    } else {
        format!("{m:.0} m")
    }
}

fn checkpoint_colour(k: usize, n: usize) -> HSLColor {
    HSLColor(k as f64 / (n.max(1) as f64 + 1.0) * 0.85, 0.85, 0.45)
}

/// Counts pattern repetitions and collects the flown legs of a plan.
/// Pattern repetitions by name, and the straight legs flown.
type Route = (BTreeMap<String, usize>, Vec<(Point, Point)>);

fn plan_route(m: &Mission, plan: &[FlownStep]) -> Result<Route, PictureError> {
    let mut reps = BTreeMap::new();
    let mut legs = Vec::new();
    let wp = |i: usize, s: &FlownStep, name: &str| {
        m.waypoints
            .iter()
            .find(|w| w.name.eq_ignore_ascii_case(name))
            .map(|w| w.pos)
            .ok_or_else(|| PictureError::UnknownWaypoint {
                step: i + 1,
                action: s.action.clone(),
                name: name.to_string(),
            })
    };
    for (i, s) in plan.iter().enumerate() {
        let a = s.action.to_ascii_lowercase();
        if a == "fly" && s.args.len() == 2 {
            legs.push((wp(i, s, &s.args[0])?, wp(i, s, &s.args[1])?));
        } else if a.starts_with("do") && s.args.len() == 3 {
            *reps.entry(s.args[2].to_ascii_lowercase()).or_insert(0) += 1;
        }
    }
    Ok((reps, legs))
}

/// The map layers over `area`, whose view is `(x0, y0, x1, y1)` metres at
/// `mpp` metres per pixel.
fn layers<DB: DrawingBackend>(
    area: &DrawingArea<DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    m: &Mission,
    view: (f64, f64, f64, f64),
    mpp: f64,
    route: &Route,
    labels: bool,
) -> Result<(), PictureError> {
    let (reps, legs) = route;
    let g = &m.graph.grid;
    area.fill(&terrain_colour(m.map.default_terrain))
        .map_err(draw_err)?;
    let (x0, y0, x1, y1) = view;
    let inside = |lo: Point, hi: Point| hi.x >= x0 && lo.x <= x1 && hi.y >= y0 && lo.y <= y1;
    for r in &m.map.regions {
        if inside(r.lo, r.hi) {
            let pts: Vec<(f64, f64)> = r.polygon.iter().map(|p| (p.x, p.y)).collect();
            area.draw(&Polygon::new(pts, terrain_colour(r.terrain).filled()))
                .map_err(draw_err)?;
        }
    }
    for c in &m.map.coast {
        area.draw(&PathElement::new(
            c.iter().map(|p| (p.x, p.y)).collect::<Vec<_>>(),
            RGBColor(60, 100, 150).stroke_width(1),
        ))
        .map_err(draw_err)?;
    }
    for o in &m.map.obstacles {
        let mut pts: Vec<(f64, f64)> = o.polygon.iter().map(|p| (p.x, p.y)).collect();
        area.draw(&Polygon::new(pts.clone(), OBSTACLE.mix(0.35).filled()))
            .map_err(draw_err)?;
        if let Some(&f) = pts.first() {
            pts.push(f);
        }
        area.draw(&PathElement::new(pts, OBSTACLE.stroke_width(1)))
            .map_err(draw_err)?;
    }
    for class in [RoadClass::BRoad, RoadClass::ARoad, RoadClass::Motorway] {
        for r in m.map.roads.iter().filter(|r| r.class == class) {
            area.draw(&PathElement::new(
                r.points.iter().map(|p| (p.x, p.y)).collect::<Vec<_>>(),
                road_style(class),
            ))
            .map_err(draw_err)?;
        }
    }
    // The sector.
    let outline: Vec<(f64, f64)> = m.sector.outline(96).iter().map(|p| (p.x, p.y)).collect();
    area.draw(&PathElement::new(outline, BLACK.stroke_width(2)))
        .map_err(draw_err)?;
    // Particles: cells holding more than one particle, one colour per checkpoint.
    let n = m.config.checkpoints;
    if let Some(mg) = &m.marginals {
        for (k, counts) in mg.counts.iter().enumerate().skip(1) {
            let col = checkpoint_colour(k, n);
            for &(node, c) in counts.iter().filter(|e| e.1 > 1) {
                let p = m.graph.node_centre(node);
                let h = g.delta * (0.35 + 0.15 * (c as f64).log10().min(3.0));
                area.draw(&Rectangle::new(
                    [(p.x - h, p.y - h), (p.x + h, p.y + h)],
                    col.filled(),
                ))
                .map_err(draw_err)?;
            }
        }
    } else if let Some(w) = &m.heuristic {
        let max = w.iter().copied().fold(0.0, f64::max);
        for (c, &v) in w.iter().enumerate().filter(|e| *e.1 > 0.0) {
            let p = g.centre(c);
            let h = g.delta / 2.0;
            let col = RGBColor(200, 30, 120).mix((0.15 + 0.7 * v / max.max(1e-12)).min(0.85));
            area.draw(&Rectangle::new(
                [(p.x - h, p.y - h), (p.x + h, p.y + h)],
                col.filled(),
            ))
            .map_err(draw_err)?;
        }
    }
    // Destinations.
    for d in m.simulation.iter().flat_map(|sim| &sim.destinations) {
        let p = m.graph.node_centre(d.node);
        if p.x < x0 || p.x > x1 || p.y < y0 || p.y > y1 {
            continue;
        }
        area.draw(&Circle::new((p.x, p.y), 5, BLACK.filled()))
            .map_err(draw_err)?;
        if !labels {
            continue;
        }
        area.draw(&Text::new(
            d.name.clone(),
            (p.x + 8.0 * mpp, p.y + 8.0 * mpp),
            ("sans-serif", 15).into_font().color(&BLACK),
        ))
        .map_err(draw_err)?;
    }
    // Candidate patterns and the plan.
    let max_rep = reps.values().copied().max().unwrap_or(1).max(1);
    for c in &m.candidates {
        let pts: Vec<(f64, f64)> = c.shape.path.iter().map(|p| (p.x, p.y)).collect();
        let flown = reps.get(&c.name.to_ascii_lowercase()).copied().unwrap_or(0);
        let style = if flown > 0 {
            let shade = 0.45 + 0.55 * flown as f64 / max_rep as f64;
            RGBColor((255.0 * shade) as u8, 20, 20).stroke_width(2 + flown.min(4) as u32)
        } else {
            RGBColor(40, 40, 40).mix(0.85).stroke_width(1)
        };
        let mut outline: Vec<(f64, f64)> = c.shape.area.iter().map(|p| (p.x, p.y)).collect();
        if let Some(&f) = outline.first() {
            outline.push(f);
        }
        area.draw(&PathElement::new(outline, PATTERN_AREA.stroke_width(2)))
            .map_err(draw_err)?;
        area.draw(&PathElement::new(pts, style)).map_err(draw_err)?;
        let label = if flown > 0 {
            format!("{} x{}", c.name, flown)
        } else {
            c.name.clone()
        };
        let at = c
            .shape
            .area
            .iter()
            .fold(c.shape.centre, |a, p| if p.y > a.y { *p } else { a });
        if !labels {
            continue;
        }
        area.draw(&Text::new(
            label,
            (c.shape.centre.x, at.y + 5.0 * mpp),
            ("sans-serif", 14).into_font().color(&BLACK),
        ))
        .map_err(draw_err)?;
    }
    for &(a, b) in legs {
        area.draw(&PathElement::new(
            vec![(a.x, a.y), (b.x, b.y)],
            RGBColor(200, 0, 0).stroke_width(2),
        ))
        .map_err(draw_err)?;
    }
    // The LKP.
    area.draw(&Cross::new((m.lkp.x, m.lkp.y), 9, RED.stroke_width(3)))
        .map_err(draw_err)?;
    if !labels {
        return Ok(());
    }
    area.draw(&Text::new(
        "LKP",
        (m.lkp.x + 10.0 * mpp, m.lkp.y - 3.0 * mpp),
        ("sans-serif", 16).into_font().color(&RED),
    ))
    .map_err(draw_err)?;
    Ok(())
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    m: &Mission,
    plan: Option<&[FlownStep]>,
) -> Result<(), PictureError> {
    root.fill(&RGBColor(200, 222, 240)).map_err(draw_err)?;
    let (plot, legend) = root.split_horizontally(WIDTH - 250);
    let g = &m.graph.grid;
    let (x0, y0) = (g.origin.x, g.origin.y);
    let (x1, y1) = (x0 + g.nx as f64 * g.delta, y0 + g.ny as f64 * g.delta);
    let title = format!(
        "{} mission, seed {}: {} candidate patterns",
        match m.config.vehicle {
            super::mission::Vehicle::Uav => "UAV",
            super::mission::Vehicle::QuadOperate => "Quadcopter (operate)",
            super::mission::Vehicle::QuadRecharge => "Quadcopter (recharge)",
        },
        m.config.seed,
        m.candidates.len()
    );
    let route = match plan {
        Some(p) => plan_route(m, p)?,
        None => (BTreeMap::new(), Vec::new()),
    };
    let chart = ChartBuilder::on(&plot)
        .caption(title, ("sans-serif", 22))
        .margin(10)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(draw_err)?;
    let area = chart.plotting_area();
    let mpp = (x1 - x0) / f64::from(WIDTH - 270);
    layers(area, m, (x0, y0, x1, y1), mpp, &route, true)?;
    // Scale bar: the power of ten nearest a fifth of the view's width.
    let (sx, sy) = (x0 + 0.05 * (x1 - x0), y0 + 0.04 * (y1 - y0));
    let bar = 10f64.powf((0.2 * (x1 - x0)).max(1e-3).log10().round());
    area.draw(&PathElement::new(
        vec![(sx, sy), (sx + bar, sy)],
        BLACK.stroke_width(3),
    ))
    .map_err(draw_err)?;
    area.draw(&Text::new(
        distance_label(bar),
        (sx, sy + 0.025 * (y1 - y0)),
        ("sans-serif", 14).into_font(),
    ))
    .map_err(draw_err)?;

    // Legend.
    let n = m.config.checkpoints;
    legend.fill(&WHITE).map_err(draw_err)?;
    let font = ("sans-serif", 14).into_font();
    let mut y = 20;
    let line = |t: &str, y: i32| {
        legend
            .draw(&Text::new(t.to_string(), (40, y), font.clone()))
            .map_err(draw_err)
    };
    line("Roads", y)?;
    for c in [RoadClass::Motorway, RoadClass::ARoad, RoadClass::BRoad] {
        y += 20;
        legend
            .draw(&PathElement::new(
                vec![(10, y + 7), (34, y + 7)],
                road_style(c),
            ))
            .map_err(draw_err)?;
        line(c.keyword(), y)?;
    }
    y += 30;
    line("Terrain", y)?;
    for t in Terrain::ALL {
        y += 20;
        legend
            .draw(&Rectangle::new(
                [(10, y), (34, y + 14)],
                terrain_colour(t).filled(),
            ))
            .map_err(draw_err)?;
        line(
            &format!("{} (p_d {})", t.keyword(), t.detection_probability()),
            y,
        )?;
    }
    y += 30;
    if m.marginals.is_some() {
        line("Particles at checkpoint", y)?;
        for (k, t) in m
            .marginals
            .iter()
            .flat_map(|mg| mg.times.iter().enumerate().skip(1))
        {
            y += 17;
            legend
                .draw(&Rectangle::new(
                    [(10, y + 2), (34, y + 13)],
                    checkpoint_colour(k, n).filled(),
                ))
                .map_err(draw_err)?;
            line(&format!("t{k} = {t:.0} s"), y)?;
        }
    } else {
        line("Heuristic probability map", y)?;
    }
    y += 30;
    legend
        .draw(&Rectangle::new(
            [(10, y), (34, y + 14)],
            OBSTACLE.mix(0.35).filled(),
        ))
        .map_err(draw_err)?;
    line("obstacle (loch, hills)", y)?;
    y += 20;
    legend
        .draw(&PathElement::new(
            vec![(10, y + 7), (34, y + 7)],
            PATTERN_AREA.stroke_width(2),
        ))
        .map_err(draw_err)?;
    line("candidate pattern area", y)?;
    y += 20;
    legend
        .draw(&PathElement::new(
            vec![(10, y + 7), (34, y + 7)],
            RGBColor(40, 40, 40).stroke_width(1),
        ))
        .map_err(draw_err)?;
    line("its flight path", y)?;
    if plan.is_some() {
        y += 20;
        legend
            .draw(&PathElement::new(
                vec![(10, y + 7), (34, y + 7)],
                RGBColor(255, 20, 20).stroke_width(4),
            ))
            .map_err(draw_err)?;
        line("flown (darker: repeated)", y)?;
    }
    // An inset round the LKP, where the early patterns crowd together.
    let half = 4.0 * m.config.profile.patterns.small_radius;
    let c = m.lkp.polar(m.sector.axis, 0.6 * half);
    let (_, inset) = legend.split_vertically(y + 40);
    let (iw, _) = inset.dim_in_pixel();
    let side = iw.saturating_sub(20).max(50);
    let (inset, _) = inset.split_vertically(side + 30);
    let zoom = ChartBuilder::on(&inset)
        .caption(
            format!("LKP, {} square", distance_label(2.0 * half)),
            ("sans-serif", 14),
        )
        .margin(8)
        .build_cartesian_2d(c.x - half..c.x + half, c.y - half..c.y + half)
        .map_err(draw_err)?;
    let zarea = zoom.plotting_area();
    layers(
        zarea,
        m,
        (c.x - half, c.y - half, c.x + half, c.y + half),
        2.0 * half / f64::from(side),
        &route,
        false,
    )?;
    root.present().map_err(draw_err)?;
    Ok(())
}

/// The picture as SVG text.
pub fn render_svg(m: &Mission, plan: Option<&[FlownStep]>) -> Result<String, PictureError> {
    let mut s = String::new();
    {
        let root = SVGBackend::with_string(&mut s, size(m)).into_drawing_area();
        draw(root, m, plan)?;
    }
    Ok(s)
}

/// The picture as PNG bytes.
pub fn render_png(m: &Mission, plan: Option<&[FlownStep]>) -> Result<Vec<u8>, PictureError> {
    let (w, h) = size(m);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        draw(root, m, plan)?;
    }
    let mut out = Vec::new();
    use image::ImageEncoder;
    image::codecs::png::PngEncoder::new(&mut out)
        .write_image(&buf, w, h, image::ColorType::Rgb8)
        .map_err(|e| PictureError::Png(e.to_string()))?;
    Ok(out)
}
