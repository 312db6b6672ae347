//! The SVG printer: a Gantt chart of a plan. One row per step (bars for
//! durative actions, diamonds for instantaneous ones) on a time axis; one
//! lane per timed literal showing when it holds; a lane of timed fluent
//! updates; the failing steps and time in red.

use crate::report::PlanReport;
use crate::text::{num, time};
use std::fmt::Write;

const ROW: f64 = 20.0;
const LABEL_W: f64 = 330.0;
const CHART_W: f64 = 860.0;
const TOP: f64 = 54.0;

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn truncate(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        s.to_string()
    } else {
        let t: String = s.chars().take(n.saturating_sub(1)).collect();
        format!("{t}…")
    }
}

/// A tick step of 1, 2 or 5 times a power of ten giving about eight ticks.
fn tick_step(span: f64) -> f64 {
    if span <= 0.0 || !span.is_finite() {
        return 1.0;
    }
    let raw = span / 8.0;
    let p = 10f64.powf(raw.log10().floor());
    for m in [1.0, 2.0, 5.0, 10.0] {
        if m * p >= raw {
            return m * p;
        }
    }
    10.0 * p
}

/// Timed-literal lanes: for each atom, the intervals in which it holds.
fn til_lanes(r: &PlanReport, end: f64) -> Vec<(String, Vec<(f64, f64)>)> {
    type Lane = (String, Vec<(f64, f64)>, Option<f64>);
    let mut lanes: Vec<Lane> = Vec::new();
    let mut timed: Vec<&crate::report::TimedInfo> =
        r.timed.iter().filter(|t| t.kind == "til").collect();
    timed.sort_by(|a, b| a.time.total_cmp(&b.time));
    for t in timed {
        let (atom, on) = match t
            .text
            .strip_prefix("(not ")
            .and_then(|s| s.strip_suffix(')'))
        {
            Some(a) => (a.to_string(), false),
            None => (t.text.clone(), true),
        };
        let idx = match lanes.iter().position(|l| l.0 == atom) {
            Some(i) => i,
            None => {
                lanes.push((atom, Vec::new(), None));
                lanes.len() - 1
            }
        };
        let lane = &mut lanes[idx];
        match (on, lane.2) {
            (true, None) => lane.2 = Some(t.time),
            (false, Some(s)) => {
                lane.1.push((s, t.time));
                lane.2 = None;
            }
            (false, None) => lane.1.push((0.0, t.time)),
            (true, Some(_)) => {}
        }
    }
    lanes
        .into_iter()
        .map(|(a, mut iv, open)| {
            if let Some(s) = open {
                iv.push((s, end));
            }
            (a, iv)
        })
        .collect()
}

/// Renders the chart.
pub fn render(r: &PlanReport, title: &str) -> String {
    let mut steps: Vec<&crate::report::StepInfo> = r.steps.iter().collect();
    steps.sort_by(|a, b| a.time.total_cmp(&b.time).then(a.number.cmp(&b.number)));
    let timed_end = r.timed.iter().map(|t| t.time).fold(0.0, f64::max);
    let end = r.makespan.max(timed_end).max(1e-9) * 1.02;
    let lanes = til_lanes(r, end);
    let tifs: Vec<&crate::report::TimedInfo> = r.timed.iter().filter(|t| t.kind == "tif").collect();
    let n_rows = steps.len() + lanes.len() + usize::from(!tifs.is_empty());
    let height = TOP + ROW * n_rows as f64 + 60.0;
    let width = LABEL_W + CHART_W + 30.0;
    let x = |t: f64| LABEL_W + (t / end) * CHART_W;
    let failing: Vec<usize> = r
        .failure
        .as_ref()
        .map(|f| f.steps.clone())
        .unwrap_or_default();
    let mut o = String::new();
    let _ = writeln!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" font-family="DejaVu Sans, Arial, sans-serif" font-size="11">"#
    );
    let _ = writeln!(o, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let verdict = match (&r.failure, r.value) {
        (None, Some(v)) => format!("valid, value {}", num(v)),
        (None, None) => "valid".to_string(),
        (Some(f), _) => format!("INVALID: {}", f.message),
    };
    let _ = writeln!(
        o,
        r#"<text x="10" y="18" font-size="13" font-weight="bold">{}</text>"#,
        esc(&truncate(&format!("{title} — {verdict}"), 160))
    );
    let _ = writeln!(
        o,
        r##"<text x="10" y="34" fill="#555">makespan {} · {} steps · tolerance {}</text>"##,
        time(r.makespan),
        r.steps.len(),
        num(r.tolerance)
    );
    // Axis and ticks.
    let axis_y = TOP - 6.0;
    let bottom = TOP + ROW * n_rows as f64;
    let _ = writeln!(
        o,
        r##"<line x1="{:.1}" y1="{axis_y:.1}" x2="{:.1}" y2="{axis_y:.1}" stroke="#333"/>"##,
        x(0.0),
        x(end)
    );
    let step = tick_step(end);
    let mut t = 0.0;
    let mut ticks = 0;
    while t <= end + 1e-9 && end.is_finite() && ticks < 100 {
        ticks += 1;
        let xt = x(t);
        let _ = writeln!(
            o,
            r##"<line x1="{xt:.1}" y1="{:.1}" x2="{xt:.1}" y2="{bottom:.1}" stroke="#e4e4e4"/>"##,
            axis_y
        );
        let _ = writeln!(
            o,
            r##"<text x="{xt:.1}" y="{:.1}" text-anchor="middle" fill="#333">{}</text>"##,
            axis_y - 4.0,
            num(t)
        );
        t += step;
    }
    // Rows.
    let mut row = 0usize;
    for s in &steps {
        let y = TOP + ROW * row as f64;
        let bad = failing.contains(&s.number);
        let color = if bad { "#d62728" } else { "#1f77b4" };
        if row.is_multiple_of(2) {
            let _ = writeln!(
                o,
                r##"<rect x="0" y="{y:.1}" width="{width:.0}" height="{ROW}" fill="#f7f7f7"/>"##
            );
        }
        let label = truncate(&format!("{}. {}", s.number, s.action), 52);
        let _ = writeln!(
            o,
            r#"<text x="10" y="{:.1}" fill="{}">{}</text>"#,
            y + 14.0,
            if bad { "#d62728" } else { "#111" },
            esc(&label)
        );
        match s.duration {
            Some(d) => {
                let (x0, x1) = (x(s.time), x(s.time + d));
                let _ = writeln!(
                    o,
                    r#"<rect x="{x0:.1}" y="{:.1}" width="{:.1}" height="{:.1}" rx="2" fill="{color}" opacity="0.85"><title>{} [{} .. {}]</title></rect>"#,
                    y + 4.0,
                    (x1 - x0).max(1.5),
                    ROW - 8.0,
                    esc(&s.action),
                    time(s.time),
                    time(s.time + d)
                );
            }
            None => {
                let cx = x(s.time);
                let cy = y + ROW / 2.0;
                let _ = writeln!(
                    o,
                    r#"<path d="M {cx:.1} {:.1} L {:.1} {cy:.1} L {cx:.1} {:.1} L {:.1} {cy:.1} Z" fill="{color}"><title>{} at {}</title></path>"#,
                    cy - 6.0,
                    cx + 6.0,
                    cy + 6.0,
                    cx - 6.0,
                    esc(&s.action),
                    time(s.time)
                );
            }
        }
        row += 1;
    }
    for (atom, ivs) in &lanes {
        let y = TOP + ROW * row as f64;
        let _ = writeln!(
            o,
            r##"<rect x="0" y="{y:.1}" width="{width:.0}" height="{ROW}" fill="#fbf6e9"/>"##
        );
        let _ = writeln!(
            o,
            r##"<text x="10" y="{:.1}" fill="#8a6d00">TIL {}</text>"##,
            y + 14.0,
            esc(&truncate(atom, 46))
        );
        for (a, b) in ivs {
            let (x0, x1) = (x(*a), x(*b));
            let _ = writeln!(
                o,
                r##"<rect x="{x0:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="#e7ba52" opacity="0.8"><title>{} holds {} .. {}</title></rect>"##,
                y + 5.0,
                (x1 - x0).max(1.0),
                ROW - 10.0,
                esc(atom),
                time(*a),
                time(*b)
            );
        }
        row += 1;
    }
    if !tifs.is_empty() {
        let y = TOP + ROW * row as f64;
        let _ = writeln!(
            o,
            r##"<rect x="0" y="{y:.1}" width="{width:.0}" height="{ROW}" fill="#eef6ee"/>"##
        );
        let _ = writeln!(
            o,
            r##"<text x="10" y="{:.1}" fill="#2c7a2c">timed fluent updates</text>"##,
            y + 14.0
        );
        let mut last_label_end = 0.0;
        let mut tifs = tifs.clone();
        tifs.sort_by(|a, b| a.time.total_cmp(&b.time));
        for t in &tifs {
            let cx = x(t.time);
            let cy = y + ROW / 2.0;
            let _ = writeln!(
                o,
                r##"<path d="M {cx:.1} {:.1} L {:.1} {cy:.1} L {cx:.1} {:.1} L {:.1} {cy:.1} Z" fill="#2ca02c"><title>{} at {}</title></path>"##,
                cy - 5.0,
                cx + 5.0,
                cy + 5.0,
                cx - 5.0,
                esc(&t.text),
                time(t.time)
            );
            let label = t.text.trim_start_matches("(= ").trim_end_matches(')');
            let label = truncate(&format!("{label})"), 34);
            // Labels that would overlap the previous one are left to the tooltip.
            if cx < last_label_end {
                continue;
            }
            last_label_end = cx + 10.0 + 5.5 * label.chars().count() as f64;
            let _ = writeln!(
                o,
                r##"<text x="{:.1}" y="{:.1}" font-size="9" fill="#2c7a2c">{}</text>"##,
                cx + 7.0,
                cy + 3.5,
                esc(&label)
            );
        }
    }
    if let Some(ft) = r.failure.as_ref().and_then(|f| f.time) {
        let xf = x(ft);
        let _ = writeln!(
            o,
            r##"<line x1="{xf:.1}" y1="{axis_y:.1}" x2="{xf:.1}" y2="{bottom:.1}" stroke="#d62728" stroke-width="2" stroke-dasharray="5,3"/>"##
        );
        let _ = writeln!(
            o,
            r##"<text x="{xf:.1}" y="{:.1}" fill="#d62728" text-anchor="middle">failure at {}</text>"##,
            bottom + 14.0,
            time(ft)
        );
    }
    let _ = writeln!(
        o,
        r##"<text x="10" y="{:.1}" fill="#555">blue: durative step · diamond: instantaneous step · yellow: timed literal holds · green diamond: timed fluent update · red: failure</text>"##,
        bottom + 34.0
    );
    o.push_str("</svg>\n");
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_steps_are_round() {
        assert_eq!(tick_step(100.0), 20.0);
        assert_eq!(tick_step(1349.0), 200.0);
        assert_eq!(tick_step(8.0), 1.0);
    }
}
