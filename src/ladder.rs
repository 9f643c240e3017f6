//! The ladder of models from Hess's smoothed theory to the full body, each rung removing
//! one approximation, all on the same blade-element kernel and inflow setting:
//! (a) `smoothed`, (b) `smoothed-rates` (frame rates kept), (c) `averaged-top` (transverse
//! angular momentum kept), (d) `rigid-symmetric` (blade elements at every step, I1 = I2),
//! (e) `rigid`. The difference between neighbouring rungs is the cost of the approximation
//! between them; the full body's release-phase scatter is the unit.

use crate::aero::AeroSettings;
use crate::divergence::{against_ensemble, landing_centroid, median, path_divergence};
use crate::ensemble::{fly_ensemble, Ensemble};
use crate::error::Error;
use crate::flight::Flight;
use crate::launch::Launch;
use crate::models::{self, Compiled, Model, ModelConfig};

/// One rung's flight: deterministic, or an ensemble over release phases (rigid rungs).
#[derive(Debug, Clone)]
pub enum RungFlight {
    One(Flight),
    Phases(Ensemble),
}

impl RungFlight {
    pub fn members(&self) -> &[Flight] {
        match self {
            RungFlight::One(f) => std::slice::from_ref(f),
            RungFlight::Phases(e) => &e.flights,
        }
    }
    /// The touchdown point (the centroid of an ensemble), x and y.
    pub fn landing_xy(&self) -> [f64; 2] {
        landing_centroid(self.members()).0
    }
    /// Median touchdown time (s).
    pub fn flight_time_s(&self) -> f64 {
        median(self.members().iter().map(|f| f.touchdown().0).collect())
    }
}

/// One rung of a ladder.
#[derive(Debug, Clone)]
pub struct Rung {
    pub model: Model,
    pub flight: RungFlight,
}

/// The difference between two neighbouring rungs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cost {
    /// Between the landing points (ensembles: their centroids), m.
    pub landing_m: f64,
    /// RMS time-aligned path divergence (median over members; ensembles of the same phases
    /// are paired phase by phase), m.
    pub path_m: f64,
}

/// The ladder's rungs for `launch`: every rung with `settings`, the rigid rungs at
/// `phases` release phases. Rows every 0.01 s or denser.
pub fn fly_ladder(
    c: &Compiled,
    launch: &Launch,
    settings: AeroSettings,
    phases: usize,
) -> Result<Vec<Rung>, Error> {
    let mut l = launch.clone();
    l.output_interval_s = Some(crate::divergence::SAMPLE_S);
    Model::LADDER
        .iter()
        .map(|&model| {
            let cfg = ModelConfig {
                inflow: Some(settings.inflow),
                reversed_load: Some(settings.reversed_load),
                ..ModelConfig::new(model)
            };
            let flight = if model.is_rigid() {
                RungFlight::Phases(fly_ensemble(c, &l, &cfg, phases)?)
            } else {
                RungFlight::One(models::fly(c, &l, &cfg)?)
            };
            Ok(Rung { model, flight })
        })
        .collect()
}

/// The difference between two rungs.
pub fn cost(a: &RungFlight, b: &RungFlight) -> Cost {
    let (la, lb) = (a.landing_xy(), b.landing_xy());
    let landing_m = (la[0] - lb[0]).hypot(la[1] - lb[1]);
    let path_m = match (a, b) {
        (RungFlight::Phases(x), RungFlight::Phases(y)) if x.flights.len() == y.flights.len() => {
            median(
                x.flights
                    .iter()
                    .zip(&y.flights)
                    .map(|(p, q)| path_divergence(p, q).rms_m)
                    .collect(),
            )
        }
        _ => median(
            a.members()
                .iter()
                .flat_map(|p| b.members().iter().map(move |q| path_divergence(p, q).rms_m))
                .collect(),
        ),
    };
    Cost { landing_m, path_m }
}

/// The costs of the neighbouring steps (a→b, b→c, c→d, d→e), then the whole a→e.
pub fn costs(rungs: &[Rung]) -> Vec<Cost> {
    let mut out: Vec<Cost> = rungs
        .windows(2)
        .map(|w| cost(&w[0].flight, &w[1].flight))
        .collect();
    if let (Some(first), Some(last)) = (rungs.first(), rungs.last()) {
        out.push(cost(&first.flight, &last.flight));
    }
    out
}

/// The last rung's (the full body's) path spread and landing cloud radius: the unit.
pub fn yardstick(rungs: &[Rung]) -> (f64, f64) {
    match rungs.last().map(|r| &r.flight) {
        Some(RungFlight::Phases(e)) => (e.path_spread_m(), e.centroid().1),
        _ => (f64::NAN, f64::NAN),
    }
}

/// Each rung measured against the full body's ensemble (the last rung).
pub fn against_full_body(rungs: &[Rung]) -> Vec<Option<crate::divergence::AgainstEnsemble>> {
    let Some(RungFlight::Phases(e)) = rungs.last().map(|r| &r.flight) else {
        return vec![None; rungs.len()];
    };
    let spread = e.path_spread_m();
    rungs
        .iter()
        .map(|r| match &r.flight {
            RungFlight::One(f) => Some(against_ensemble(f, &e.flights, spread)),
            RungFlight::Phases(x) => Some(against_ensemble(&x.flights[0], &e.flights, spread)),
        })
        .collect()
}

/// One cell of the smoothing map: the smoothed flight against the full body's ensemble,
/// both with `settings`.
#[derive(Debug, Clone)]
pub struct MapCell {
    pub smoothed: Flight,
    pub full_body: Ensemble,
    pub against: crate::divergence::AgainstEnsemble,
}

/// Flies `launch` in `smoothed` and in `rigid` at `phases` release phases with `settings`
/// (rows every 0.01 s or denser; `rigid_rtol` replaces the reference tolerance) and
/// measures the first against the second.
pub fn map_cell(
    c: &Compiled,
    launch: &Launch,
    settings: AeroSettings,
    phases: usize,
    rigid_rtol: Option<f64>,
) -> Result<MapCell, Error> {
    let mut l = launch.clone();
    l.output_interval_s = Some(crate::divergence::SAMPLE_S);
    let cfg = |m: Model| ModelConfig {
        inflow: Some(settings.inflow),
        reversed_load: Some(settings.reversed_load),
        ..ModelConfig::new(m)
    };
    let smoothed = models::fly(c, &l, &cfg(Model::Smoothed))?;
    let rigid = ModelConfig {
        rtol: rigid_rtol,
        ..cfg(Model::Rigid)
    };
    let full_body = fly_ensemble(c, &l, &rigid, phases)?;
    let against = against_ensemble(&smoothed, &full_body.flights, full_body.path_spread_m());
    Ok(MapCell {
        smoothed,
        full_body,
        against,
    })
}
