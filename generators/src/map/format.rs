//! The tplan map file format (docs/map-format.md): one record per line,
//! whitespace-separated fields, names in double quotes, `#` comments.
//!
//! ```text
//! tplan-map 1
//! name "Scotland"
//! attribution "GeoNames, geonames.org (CC BY 4.0)"
//! default-terrain rough
//! place "Glasgow" 55.86515 -4.25763 626410
//! road "M8" motorway 20 70 55.94838 -4.76121 55.93464 -4.68950
//! region urban 55.85 -4.30 55.85 -4.20 55.90 -4.20
//! obstacle "Loch Ness" 57.39 -4.34 57.14 -4.68 57.15 -4.66
//! coast 55.25 -7.79 55.25 -7.79
//! ```

use super::{LatLon, Map, Obstacle, Place, Region, Road, RoadClass, Terrain};
use std::fmt::Write as _;

/// A map file that cannot be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MapError {
    #[error("map line {line}: {message}")]
    Syntax { line: usize, message: String },
    #[error("map file does not start with `tplan-map 1`")]
    MissingHeader,
}

fn err(line: usize, message: impl Into<String>) -> MapError {
    MapError::Syntax {
        line,
        message: message.into(),
    }
}

/// Splits a line into fields; `"..."` is one field (no escapes).
fn tokens(line: &str, no: usize) -> Result<Vec<&str>, MapError> {
    let mut out = Vec::new();
    let mut rest = line.trim_start();
    while !rest.is_empty() {
        if rest.starts_with('#') {
            break;
        }
        if let Some(body) = rest.strip_prefix('"') {
            let end = body
                .find('"')
                .ok_or_else(|| err(no, "unterminated quoted name"))?;
            out.push(&body[..end]);
            rest = body[end + 1..].trim_start();
        } else {
            let end = rest.find(char::is_whitespace).unwrap_or(rest.len());
            out.push(&rest[..end]);
            rest = rest[end..].trim_start();
        }
    }
    Ok(out)
}

fn number(s: &str, no: usize, what: &str) -> Result<f64, MapError> {
    let v: f64 = s
        .parse()
        .map_err(|_| err(no, format!("{what}: `{s}` is not a number")))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(err(no, format!("{what}: `{s}` is not finite")))
    }
}

fn lat_lon(lat: &str, lon: &str, no: usize) -> Result<LatLon, MapError> {
    let lat = number(lat, no, "latitude")?;
    let lon = number(lon, no, "longitude")?;
    if !(-90.0..=90.0).contains(&lat) || !(-180.0..=180.0).contains(&lon) {
        return Err(err(
            no,
            format!("({lat}, {lon}) is not a latitude/longitude"),
        ));
    }
    Ok(LatLon { lat, lon })
}

fn points(fields: &[&str], no: usize, min: usize) -> Result<Vec<LatLon>, MapError> {
    if !fields.len().is_multiple_of(2) {
        return Err(err(no, "coordinates come in latitude/longitude pairs"));
    }
    let pts = fields
        .chunks(2)
        .map(|c| lat_lon(c[0], c[1], no))
        .collect::<Result<Vec<_>, _>>()?;
    if pts.len() < min {
        return Err(err(
            no,
            format!("needs at least {min} points, has {}", pts.len()),
        ));
    }
    Ok(pts)
}

fn terrain(s: &str, no: usize) -> Result<Terrain, MapError> {
    Terrain::from_keyword(s).ok_or_else(|| {
        err(
            no,
            format!("unknown terrain `{s}` (rough, mountainous, urban, suburban, forested)"),
        )
    })
}

/// Parses a map file.
pub fn parse_map(text: &str) -> Result<Map, MapError> {
    let mut map = Map {
        name: String::new(),
        attribution: Vec::new(),
        default_terrain: Terrain::Rough,
        places: Vec::new(),
        roads: Vec::new(),
        regions: Vec::new(),
        obstacles: Vec::new(),
        coast: Vec::new(),
    };
    let mut header = false;
    for (i, line) in text.lines().enumerate() {
        let no = i + 1;
        let f = tokens(line, no)?;
        let Some((&kw, args)) = f.split_first() else {
            continue;
        };
        if !header {
            if kw == "tplan-map" && args == ["1"] {
                header = true;
                continue;
            }
            return Err(MapError::MissingHeader);
        }
        let want = |n: usize| {
            if args.len() == n {
                Ok(())
            } else {
                Err(err(
                    no,
                    format!("`{kw}` takes {n} fields, found {}", args.len()),
                ))
            }
        };
        match kw {
            "name" => {
                want(1)?;
                map.name = args[0].to_string();
            }
            "attribution" => {
                want(1)?;
                map.attribution.push(args[0].to_string());
            }
            "default-terrain" => {
                want(1)?;
                map.default_terrain = terrain(args[0], no)?;
            }
            "place" => {
                want(4)?;
                let pos = lat_lon(args[1], args[2], no)?;
                let population = args[3]
                    .parse()
                    .map_err(|_| err(no, format!("population `{}` is not a count", args[3])))?;
                map.places.push(Place {
                    name: args[0].to_string(),
                    pos,
                    population,
                });
            }
            "road" => {
                if args.len() < 4 {
                    return Err(err(no, "`road` needs a name, class, two speeds and points"));
                }
                let class = RoadClass::from_keyword(args[1]).ok_or_else(|| {
                    err(
                        no,
                        format!(
                            "unknown road class `{}` (motorway, a-road, b-road)",
                            args[1]
                        ),
                    )
                })?;
                let vmin = number(args[2], no, "minimum speed")?;
                let vmax = number(args[3], no, "maximum speed")?;
                if vmin <= 0.0 || vmax < vmin {
                    return Err(err(
                        no,
                        format!("speeds {vmin}-{vmax} mph: need 0 < min <= max"),
                    ));
                }
                map.roads.push(Road {
                    name: args[0].to_string(),
                    class,
                    vmin_mph: vmin,
                    vmax_mph: vmax,
                    points: points(&args[4..], no, 2)?,
                });
            }
            "region" => {
                let Some((t, rest)) = args.split_first() else {
                    return Err(err(no, "`region` needs a terrain and points"));
                };
                map.regions.push(Region {
                    terrain: terrain(t, no)?,
                    polygon: points(rest, no, 3)?,
                });
            }
            "obstacle" => {
                let Some((name, rest)) = args.split_first() else {
                    return Err(err(no, "`obstacle` needs a name and points"));
                };
                map.obstacles.push(Obstacle {
                    name: name.to_string(),
                    polygon: points(rest, no, 3)?,
                });
            }
            "coast" => map.coast.push(points(args, no, 2)?),
            other => return Err(err(no, format!("unknown record `{other}`"))),
        }
    }
    if !header {
        return Err(MapError::MissingHeader);
    }
    Ok(map)
}

fn push_points(out: &mut String, pts: &[LatLon]) {
    for p in pts {
        let _ = write!(out, " {:.5} {:.5}", p.lat, p.lon);
    }
}

/// Writes a map in the file format (5 decimals, about 1 m).
pub fn write_map(map: &Map, comments: &[String]) -> String {
    let mut out = String::from("tplan-map 1\n");
    for c in comments {
        let _ = writeln!(out, "# {c}");
    }
    let _ = writeln!(out, "name \"{}\"", map.name);
    for a in &map.attribution {
        let _ = writeln!(out, "attribution \"{a}\"");
    }
    let _ = writeln!(out, "default-terrain {}", map.default_terrain.keyword());
    for p in &map.places {
        let _ = writeln!(
            out,
            "place \"{}\" {:.5} {:.5} {}",
            p.name, p.pos.lat, p.pos.lon, p.population
        );
    }
    for r in &map.roads {
        let _ = write!(
            out,
            "road \"{}\" {} {} {}",
            r.name,
            r.class.keyword(),
            r.vmin_mph,
            r.vmax_mph
        );
        push_points(&mut out, &r.points);
        out.push('\n');
    }
    for r in &map.regions {
        out.push_str("region ");
        out.push_str(r.terrain.keyword());
        push_points(&mut out, &r.polygon);
        out.push('\n');
    }
    for o in &map.obstacles {
        let _ = write!(out, "obstacle \"{}\"", o.name);
        push_points(&mut out, &o.polygon);
        out.push('\n');
    }
    for c in &map.coast {
        out.push_str("coast");
        push_points(&mut out, c);
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: &str = "tplan-map 1\n# a comment\nname \"Tiny\"\nattribution \"me\"\n\
        default-terrain rough\nplace \"A Town\" 56.0 -4.0 1200\n\
        road \"M1\" motorway 20 70 56.0 -4.0 56.1 -4.1  # trailing\n\
        region urban 56.0 -4.0 56.0 -3.9 56.1 -3.9\nobstacle \"Loch\" 56 -4 56 -3.9 56.1 -3.9\n\
        coast 55 -5 55.1 -5.1\n";

    #[test]
    fn parses_and_round_trips() {
        let map = parse_map(SMALL).expect("parses");
        assert_eq!(map.name, "Tiny");
        assert_eq!(map.places[0].name, "A Town");
        assert_eq!(map.roads[0].class, RoadClass::Motorway);
        assert_eq!(map.roads[0].points.len(), 2);
        assert_eq!(map.regions[0].terrain, Terrain::Urban);
        let again = parse_map(&write_map(&map, &["c".into()])).expect("round trip");
        assert_eq!(again, map);
    }

    #[test]
    fn never_panics_on_truncated_or_mangled_input() {
        let text = &crate::map::SCOTLAND_MAP[..4000];
        for end in (0..text.len()).filter(|&i| text.is_char_boundary(i)) {
            let _ = parse_map(&text[..end]);
        }
        for (i, b) in [b'"', b' ', b'x', b'-', b'9']
            .iter()
            .cycle()
            .take(200)
            .enumerate()
        {
            let mut bytes = text.as_bytes().to_vec();
            bytes[(i * 37) % text.len()] = *b;
            if let Ok(s) = std::str::from_utf8(&bytes) {
                let _ = parse_map(s);
            }
        }
    }

    #[test]
    fn reports_bad_lines() {
        let bad = |s: &str| {
            parse_map(&format!("tplan-map 1\n{s}\n"))
                .unwrap_err()
                .to_string()
        };
        assert!(bad("road \"x\" lane 20 30 1 1 2 2").contains("unknown road class"));
        assert!(bad("road \"x\" motorway 20 30 1 1").contains("at least 2"));
        assert!(bad("region urban 1 1 2").contains("pairs"));
        assert!(bad("place \"x\" 95 1 3").contains("latitude"));
        assert!(bad("place \"x 1 1 3").contains("unterminated"));
        assert!(bad("road \"x\" motorway 40 30 1 1 2 2").contains("min <= max"));
        assert!(bad("lake 1 2").contains("unknown record"));
        assert_eq!(parse_map("name \"x\"\n"), Err(MapError::MissingHeader));
        assert_eq!(parse_map(""), Err(MapError::MissingHeader));
    }
}
