//! `tplan gen uav|quadcopter`: generate a search-and-tracking mission
//! (domain.pddl, problem.pddl, map.svg, map.png) with the `generators` crate.

use anyhow::{bail, Context};
use clap::{Args, ValueEnum};
use generators::map::{parse_map, scotland, LatLon};
use generators::sat::emit::{domain_text, problem_text};
use generators::sat::mission::{
    generate, MarginalCount, MissionConfig, PdSource, RewardShape, Vehicle, Wind,
};
use generators::sat::picture::{render_png, render_svg, FlownStep};
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum VehicleArg {
    Uav,
    Quadcopter,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum VariantArg {
    Operate,
    Recharge,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum PdArg {
    /// Monte Carlo simulation of the target (the paper's method).
    Mcs,
    /// Hand-built road density / terrain / distance map (the paper's baseline).
    Heuristic,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ScenarioArg {
    /// Outdoor search over Scotland (the paper's Sect. 8.1 simulation).
    Scotland,
    /// The paper's indoor quadcopter flights (Sect. 8.2, Table 7) in a 20.5 x 8.37 m room.
    PaperIndoor,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum RewardArg {
    /// Base of half the peak over the window, the peak while the target is most likely inside (Table 3).
    Paper,
    /// Four equal-width steps of a lifted Gaussian (tplan's own).
    Gaussian,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum MarginalArg {
    /// Every particle, arrived ones included: q = count / M (the paper).
    All,
    /// Only particles still travelling.
    EnRoute,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum WindArg {
    Light,
    Strong,
}

#[derive(Args)]
pub struct GenArgs {
    /// The observing vehicle.
    #[arg(value_enum)]
    pub vehicle: VehicleArg,
    /// Quadcopter domain variant: a flight-time envelope or battery recharges.
    #[arg(long, value_enum, default_value_t = VariantArg::Operate)]
    pub variant: VariantArg,
    /// `scotland` (built in) or a map file (docs/map-format.md).
    #[arg(long, default_value = "scotland")]
    pub map: String,
    /// `paper-indoor`: the paper's indoor quadcopter numbers and room (the map is then the room).
    #[arg(long, value_enum, default_value_t = ScenarioArg::Scotland)]
    pub scenario: ScenarioArg,
    /// The target's last known position, `LAT,LON` (default: the M8 east of Glasgow).
    #[arg(long, value_name = "LAT,LON", allow_hyphen_values = true)]
    pub lkp: Option<String>,
    /// The target's mean bearing, degrees clockwise from north (default 70).
    #[arg(long, allow_hyphen_values = true)]
    pub bearing: Option<f64>,
    /// Half of the search sector's opening angle, degrees.
    #[arg(long, default_value_t = 60.0)]
    pub half_angle: f64,
    /// Random seed of the Monte Carlo simulation.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Number of particles.
    #[arg(long, default_value_t = 10_000)]
    pub particles: usize,
    /// Number of checkpoints (default: 17 for the UAV, 8 for the quadcopter).
    #[arg(long)]
    pub checkpoints: Option<usize>,
    /// Seconds between checkpoints.
    #[arg(long, default_value_t = 150.0)]
    pub spacing: f64,
    /// Grid cell side δ in metres (default: 500 for the UAV, 250 for the quadcopter).
    #[arg(long)]
    pub delta: Option<f64>,
    /// Where the probability map comes from.
    #[arg(long, value_enum, default_value_t = PdArg::Mcs)]
    pub pd: PdArg,
    /// At most this many candidate patterns (default: 20 UAV, 12 quadcopter and indoor).
    #[arg(long)]
    pub max_patterns: Option<usize>,
    /// Pattern centres per checkpoint (1: the most probable cell, as in the paper).
    #[arg(long, default_value_t = 1)]
    pub modes: usize,
    /// Leave out the per-destination-stream candidates (the paper's rule only).
    #[arg(long)]
    pub no_streams: bool,
    /// Which particles the marginals count.
    #[arg(long, value_enum, default_value_t = MarginalArg::All)]
    pub marginal: MarginalArg,
    /// The reward's time profile.
    #[arg(long, value_enum, default_value_t = RewardArg::Paper)]
    pub reward: RewardArg,
    /// Seconds from the loss of the target to the problem's time 0.
    #[arg(long, default_value_t = 0.0)]
    pub since_loss: f64,
    /// Spiral and expanding-square turns; sector-search triangles (default 2; sectors use at least 3).
    #[arg(long)]
    pub turns: Option<u32>,
    /// Lawnmower legs (default: 5 UAV, 4 quadcopter).
    #[arg(long)]
    pub legs: Option<u32>,
    /// Quadcopter battery use: light or strong wind.
    #[arg(long, value_enum, default_value_t = WindArg::Light)]
    pub wind: WindArg,
    /// Draw this plan's route on the pictures (IPC plan file for the mission).
    #[arg(long, value_name = "PLANFILE")]
    pub plan: Option<PathBuf>,
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
}

fn parse_lkp(s: &str) -> anyhow::Result<LatLon> {
    let (a, b) = s.split_once(',').context("--lkp wants LAT,LON")?;
    let lat: f64 = a.trim().parse().context("--lkp latitude")?;
    let lon: f64 = b.trim().parse().context("--lkp longitude")?;
    if !(-90.0..=90.0).contains(&lat) || !(-180.0..=180.0).contains(&lon) {
        bail!("--lkp {lat},{lon} is not a latitude/longitude");
    }
    Ok(LatLon { lat, lon })
}

/// Writes `bytes` to `path` atomically ([`pddl::output::write_atomically`]).
fn write_atomic(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    pddl::output::write_atomically(path, bytes)
        .with_context(|| format!("writing {}", path.display()))
}

fn read_plan(path: &Path) -> anyhow::Result<Vec<FlownStep>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let mut sm = pddl::SourceMap::new();
    let id = sm.add(path.display().to_string(), text.clone());
    let plans = match pddl::parse::parse_plans(&text, id) {
        Ok(p) => p,
        Err(d) => bail!("{}", pddl::render::render(&d, &sm)),
    };
    let plan = plans
        .into_iter()
        .last()
        .context("the plan file holds no plan")?;
    Ok(plan
        .steps
        .iter()
        .map(|s| FlownStep {
            action: s.action.as_str().to_string(),
            args: s.args.iter().map(|a| a.as_str().to_string()).collect(),
            start: s.time.unwrap_or(0.0),
            duration: s.duration.unwrap_or(0.0),
        })
        .collect())
}

pub fn run(args: GenArgs) -> anyhow::Result<ExitCode> {
    let indoor = args.scenario == ScenarioArg::PaperIndoor;
    if indoor && args.vehicle == VehicleArg::Uav {
        bail!("--scenario paper-indoor is for the quadcopter");
    }
    let map = if indoor {
        generators::map::indoor::paper_room()
    } else if args.map == "scotland" {
        scotland().context("the built-in Scotland map")?
    } else {
        let text = std::fs::read_to_string(&args.map)
            .with_context(|| format!("reading map {}", args.map))?;
        parse_map(&text).with_context(|| format!("map {}", args.map))?
    };
    let vehicle = match (args.vehicle, args.variant) {
        (VehicleArg::Uav, _) => Vehicle::Uav,
        (VehicleArg::Quadcopter, VariantArg::Operate) => Vehicle::QuadOperate,
        (VehicleArg::Quadcopter, VariantArg::Recharge) => Vehicle::QuadRecharge,
    };
    let mut cfg = if indoor {
        MissionConfig::paper_indoor(vehicle)
    } else {
        MissionConfig::new(vehicle)
    };
    if let Some(l) = &args.lkp {
        cfg.lkp = parse_lkp(l)?;
    }
    if let Some(b) = args.bearing {
        cfg.bearing_deg = b;
    }
    if !indoor || args.half_angle != 60.0 {
        cfg.half_angle_deg = args.half_angle;
    }
    cfg.seed = args.seed;
    cfg.particles = args.particles;
    if let Some(c) = args.checkpoints {
        cfg.checkpoints = c;
    }
    if !indoor || args.spacing != 150.0 {
        cfg.spacing = args.spacing;
    }
    if let Some(d) = args.delta {
        cfg.delta = d;
    }
    cfg.pd = match args.pd {
        PdArg::Mcs => PdSource::Mcs,
        PdArg::Heuristic => PdSource::Heuristic,
    };
    if let Some(n) = args.max_patterns {
        cfg.max_patterns = n;
    }
    if !(1..=10).contains(&args.modes) {
        bail!("--modes must be between 1 and 10");
    }
    cfg.modes_per_checkpoint = args.modes;
    cfg.stream_candidates = !args.no_streams;
    cfg.marginal = match args.marginal {
        MarginalArg::All => MarginalCount::All,
        MarginalArg::EnRoute => MarginalCount::EnRoute,
    };
    cfg.reward_shape = match args.reward {
        RewardArg::Paper => RewardShape::Paper,
        RewardArg::Gaussian => RewardShape::Gaussian,
    };
    if !(args.since_loss.is_finite() && args.since_loss >= 0.0) {
        bail!("--since-loss must be a non-negative number of seconds");
    }
    cfg.since_loss = args.since_loss;
    if let Some(t) = args.turns {
        if t == 0 || t > 50 {
            bail!("--turns must be between 1 and 50");
        }
        cfg.profile.patterns.turns = t;
    }
    if let Some(l) = args.legs {
        if !(2..=100).contains(&l) {
            bail!("--legs must be between 2 and 100");
        }
        cfg.profile.patterns.legs = l;
    }
    cfg.profile.wind = match args.wind {
        WindArg::Light => Wind::Light,
        WindArg::Strong => Wind::Strong,
    };
    let plan = args.plan.as_deref().map(read_plan).transpose()?;
    let mission = generate(&map, &cfg)?;
    // The settings that determine the mission, in command-line form.
    let command = format!(
        "tplan gen {}{}{} --lkp {},{} --bearing {} --half-angle {} --seed {} --particles {} --checkpoints {} --spacing {} --delta {} --pd {} --max-patterns {} --modes {}{} --marginal {} --reward {}{} --turns {} --legs {}{}",
        if vehicle == Vehicle::Uav { "uav" } else { "quadcopter" },
        match vehicle {
            Vehicle::Uav => "",
            Vehicle::QuadOperate => " --variant operate",
            Vehicle::QuadRecharge => " --variant recharge",
        },
        if indoor {
            " --scenario paper-indoor".to_string()
        } else if args.map == "scotland" {
            String::new()
        } else {
            format!(" --map {}", args.map)
        },
        cfg.lkp.lat,
        cfg.lkp.lon,
        cfg.bearing_deg,
        cfg.half_angle_deg,
        cfg.seed,
        cfg.particles,
        cfg.checkpoints,
        cfg.spacing,
        cfg.delta,
        if cfg.pd == PdSource::Mcs { "mcs" } else { "heuristic" },
        cfg.max_patterns,
        cfg.modes_per_checkpoint,
        if cfg.stream_candidates { "" } else { " --no-streams" },
        match cfg.marginal {
            MarginalCount::All => "all",
            MarginalCount::EnRoute => "en-route",
        },
        match cfg.reward_shape {
            RewardShape::Paper => "paper",
            RewardShape::Gaussian => "gaussian",
        },
        if cfg.since_loss > 0.0 {
            format!(" --since-loss {}", cfg.since_loss)
        } else {
            String::new()
        },
        cfg.profile.patterns.turns,
        cfg.profile.patterns.legs,
        if vehicle == Vehicle::Uav { String::new() } else if cfg.profile.wind == Wind::Strong { " --wind strong".into() } else { " --wind light".into() },
    );
    let problem = problem_text(&mission, &command);
    let svg = render_svg(&mission, plan.as_deref())?;
    let png = render_png(&mission, plan.as_deref())?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    write_atomic(
        &args.out.join("domain.pddl"),
        domain_text(vehicle).as_bytes(),
    )?;
    write_atomic(&args.out.join("problem.pddl"), problem.as_bytes())?;
    write_atomic(&args.out.join("map.svg"), svg.as_bytes())?;
    write_atomic(&args.out.join("map.png"), &png)?;
    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "{} candidate patterns, {} waypoints; grid {}x{} ({} road cells), {} destinations",
        mission.candidates.len(),
        mission.waypoints.len(),
        mission.graph.grid.nx,
        mission.graph.grid.ny,
        mission.graph.node_count(),
        mission
            .simulation
            .as_ref()
            .map_or(0, |sim| sim.destinations.len())
    )?;
    for f in ["domain.pddl", "problem.pddl", "map.svg", "map.png"] {
        writeln!(out, "wrote {}", args.out.join(f).display())?;
    }
    Ok(ExitCode::SUCCESS)
}
