//! Running a train: its response (per mesh, per body) and the sampling observer.

use super::model::GearTrain;
use crate::contact::ContactLaw;
use crate::error::{Error, Result};
use crate::geometry::Flank;
use crate::ode::{Control, Direction, Event, EventAction, Observer, OdeSystem, Stats, Step};
use crate::pair::{ContactState, Impact, MAX_SAMPLES, PinionDrive, Response, Sample, Simulation};

/// The sampled motion of every body: one column per body and quantity.
#[derive(Debug, Clone, Default, PartialEq)]
#[non_exhaustive]
pub struct BodyColumns {
    /// Angle in the body's forward sense \[rad\].
    pub theta: Vec<f64>,
    /// Speed in the forward sense \[rad/s\].
    pub omega: Vec<f64>,
    /// Angular acceleration \[rad/s^2\].
    pub alpha: Vec<f64>,
    /// Global `X` displacement \[m\] (0 without lateral freedom).
    pub x: Vec<f64>,
    /// Global `Y` displacement \[m\].
    pub y: Vec<f64>,
    /// Magnitude of the bearing force (spring and damper, both directions) \[N\].
    pub bearing_force: Vec<f64>,
}

/// A simulated train response on a uniform time grid.
///
/// Every mesh has a [`Response`] of its own, with the pair's columns in the mesh's frame
/// ([`TrainResponse::mesh`]): DTE, gap rates, flank forces, stiffnesses, contact state,
/// the mesh's impacts; `theta_p`/`omega_p`, `theta_g`/`omega_g`, `alpha_g` and the bearing
/// forces are those of the mesh's pinion and gear bodies, `drive_torque` is the train's.
/// So every analysis of a pair's response ([`RattleMetrics`](crate::analysis::RattleMetrics),
/// spectra of [`Response::dte`]) works on any mesh of the train.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TrainResponse {
    t: Vec<f64>,
    meshes: Vec<Response>,
    bodies: Vec<BodyColumns>,
    drive_torque: Vec<f64>,
    stats: Stats,
    sample_rate: f64,
}

impl TrainResponse {
    /// Times \[s\].
    pub fn t(&self) -> &[f64] {
        &self.t
    }
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }
    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
    /// The response of mesh `i` (see the type's docs for its columns).
    ///
    /// # Panics
    /// If `i` is not a mesh index.
    pub fn mesh(&self, i: usize) -> &Response {
        &self.meshes[i]
    }
    /// Every mesh's response, in mesh order.
    pub fn meshes(&self) -> &[Response] {
        &self.meshes
    }
    /// The motion of body `b`.
    ///
    /// # Panics
    /// If `b` is not a body index.
    pub fn body(&self, b: usize) -> &BodyColumns {
        &self.bodies[b]
    }
    /// The drive torque \[N m\]: under a prescribed motion the torque needed to drive the
    /// drive's rotor, under an applied torque that torque.
    pub fn drive_torque(&self) -> &[f64] {
        &self.drive_torque
    }
    /// Integrator statistics.
    pub fn stats(&self) -> Stats {
        self.stats
    }
    /// Sample rate \[Hz\].
    pub fn sample_rate(&self) -> f64 {
        self.sample_rate
    }
}

/// Samples the dense output on the grid; turns contact onsets into impacts of their mesh.
struct Recorder<'a> {
    train: &'a GearTrain,
    out: &'a mut TrainResponse,
    t_start: f64,
    t_end: f64,
    dt: f64,
    next: usize,
    last: usize,
    buf: Vec<f64>,
}

impl Recorder<'_> {
    fn time(&self, k: usize) -> f64 {
        (self.t_start + k as f64 * self.dt).min(self.t_end)
    }
}

impl Observer<f64> for Recorder<'_> {
    fn needs_dense(&self, _t_prev: f64, t: f64) -> bool {
        self.next <= self.last && self.time(self.next) <= t
    }

    fn on_step(&mut self, step: &Step<'_, f64>) -> Control {
        while self.next <= self.last && self.time(self.next) <= step.t() {
            let t = self.time(self.next);
            step.dense(t, &mut self.buf);
            self.train.record(t, &self.buf, self.out);
            self.next += 1;
        }
        Control::Continue
    }

    fn on_event(&mut self, event: &Event<f64>, y: &mut [f64]) -> EventAction {
        let e = self.train.event_map()[event.index];
        if let Some(flank) = e.event.onset()
            && event.direction == Direction::Rising
        {
            let rates = self.train.gap_rates(event.t, y, e.mesh);
            self.out.meshes[e.mesh].push_impact(Impact::new(event.t, flank, rates[flank.index()]));
        }
        EventAction::Continue
    }
}

impl GearTrain {
    /// The gap rates of mesh `i` at `(t, y)` \[m/s\].
    fn gap_rates(&self, t: f64, y: &[f64], i: usize) -> [f64; 2] {
        self.with_scratch(|s| {
            self.rotor_kinematics(t, y, s);
            self.mesh_kinematics(i, y, s).rate
        })
    }

    /// Appends the sample at `(t, y)` to `out`.
    fn record(&self, t: f64, y: &[f64], out: &mut TrainResponse) {
        let n = self.positions;
        let (ne, nl) = (self.edges.len(), self.lateral.len());
        self.with_scratch(|s| {
            let alpha0 = self.rotor_kinematics(t, y, s);
            s.torque.fill(0.0);
            s.force.fill([0.0; 2]);
            let mut samples = Vec::with_capacity(self.meshes.len());
            for i in 0..self.meshes.len() {
                let k = self.mesh_kinematics(i, y, s);
                let (normal, stiffness) = self.mesh_load(i, &k, true, s);
                let law = &self.meshes[i].pair.contact;
                let [rp, rg] = self.meshes[i].rotors;
                let [x_p, x_g, y_p, y_g] = k.lateral;
                let sample = Sample {
                    t,
                    dte: k.gap[0],
                    dte_rate: k.rate[0],
                    gap_coast: k.gap[1],
                    theta_p: s.theta[rp],
                    omega_p: s.omega[rp],
                    theta_g: s.theta[rg],
                    omega_g: s.omega[rg],
                    x_p,
                    x_g,
                    y_p,
                    y_g,
                    force_drive: normal[0],
                    force_coast: normal[1],
                    k_drive: stiffness[0],
                    k_coast: stiffness[1],
                    contact: ContactState::from_flags(
                        law.in_contact(Flank::Drive, k.gap[0]),
                        law.in_contact(Flank::Coast, k.gap[1]),
                    ),
                    ..Sample::default()
                };
                samples.push(sample);
            }
            self.support_loads(y, s);
            let root_torque = s.torque[self.root];
            self.accelerations(t, alpha0, s);
            let drive_torque = match &self.drive {
                PinionDrive::Prescribed(m) => {
                    self.rotors[self.root].inertia * m.acceleration(t) - root_torque
                }
                PinionDrive::Torque(tp) => tp(t),
            };
            let mut bearing = vec![0.0; self.bodies.len()];
            for (b, col) in out.bodies.iter_mut().enumerate() {
                let r = self.body_rotor[b];
                col.theta.push(s.theta[r]);
                col.omega.push(s.omega[r]);
                col.alpha.push(s.alpha[r]);
                let (mut px, mut py) = (0.0, 0.0);
                if let Some(l) = self.body_lateral[b] {
                    let lb = &self.lateral[l];
                    px = y[ne + l];
                    py = y[ne + nl + l];
                    let fx = lb.stiffness[0] * px + lb.damping[0] * y[n + ne + l];
                    let fy = lb.stiffness[1] * py + lb.damping[1] * y[n + ne + nl + l];
                    bearing[b] = fx.hypot(fy);
                }
                col.x.push(px);
                col.y.push(py);
                col.bearing_force.push(bearing[b]);
            }
            for (i, mut sample) in samples.into_iter().enumerate() {
                let [bp, bg] = self.meshes[i].bodies;
                sample.alpha_g = s.alpha[self.meshes[i].rotors[1]];
                sample.drive_torque = drive_torque;
                sample.bearing_force_pinion = bearing[bp];
                sample.bearing_force_gear = bearing[bg];
                out.meshes[i].push(&sample);
            }
            out.t.push(t);
            out.drive_torque.push(drive_torque);
        });
    }

    fn validate(&self, sim: &Simulation) -> Result<Vec<f64>> {
        let (t0, t1, rate) = (sim.t_start, sim.t_end, sim.sample_rate);
        if !t0.is_finite() {
            return Err(Error::invalid("t_start", t0, "must be finite"));
        }
        if !(t1 > t0) || !t1.is_finite() {
            return Err(Error::invalid(
                "t_end",
                t1,
                format!("must be finite and greater than t_start = {t0}"),
            ));
        }
        if !(rate > 0.0) || !rate.is_finite() || !((t1 - t0) * rate <= MAX_SAMPLES) {
            return Err(Error::invalid(
                "sample_rate",
                rate,
                "must be finite and positive, and give at most 1e9 samples",
            ));
        }
        let y0 = sim
            .initial_state
            .clone()
            .unwrap_or_else(|| self.initial_state());
        if y0.len() != self.dim() {
            return Err(Error::invalid(
                "initial_state",
                y0.len(),
                format!("length must be the state dimension {}", self.dim()),
            ));
        }
        if let Some(bad) = y0.iter().find(|v| !v.is_finite()) {
            return Err(Error::invalid("initial_state", *bad, "must be finite"));
        }
        Ok(y0)
    }

    /// Simulates the train with the pair's [`Simulation`] settings (its initial state is the
    /// train's, see [`GearTrain`]'s state layout).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for invalid settings, [`Error::Integration`] if the
    /// integrator fails.
    ///
    /// # Examples
    /// ```
    /// use geardyn::train::{Body, GearTrain, Mesh};
    /// use geardyn::{PrescribedMotion, Simulation};
    /// let train = GearTrain::builder()
    ///     .body(Body::new("p", 1.0e-4))
    ///     .body(Body::new("g", 2.3e-3).drag_torque(0.2))
    ///     .mesh(Mesh::new("p", "g"))
    ///     .drive("p", PrescribedMotion::paper())
    ///     .build()?;
    /// let r = train.simulate(&Simulation::new(0.02))?;
    /// assert_eq!(r.len(), r.mesh(0).len());
    /// assert!(r.mesh(0).impacts().len() > 0);
    /// # Ok::<(), geardyn::Error>(())
    /// ```
    pub fn simulate(&self, sim: &Simulation) -> Result<TrainResponse> {
        let y0 = self.validate(sim)?;
        let mut out = TrainResponse {
            meshes: vec![Response::new(sim.sample_rate); self.meshes.len()],
            bodies: vec![BodyColumns::default(); self.bodies.len()],
            sample_rate: sim.sample_rate,
            ..TrainResponse::default()
        };
        let dt = 1.0 / sim.sample_rate;
        let last = ((sim.t_end - sim.t_start) / dt * (1.0 + 1e-12)).floor() as usize;
        self.record(sim.t_start, &y0, &mut out);
        let mut solver = sim.solver.clone();
        if let Some(rates) = sim.atol_rates {
            let n = self.positions;
            let mut per = vec![sim.atol; 2 * n];
            per[n..].fill(rates);
            solver = solver.atol_per_component(per);
        }
        if !sim.contact_events {
            let mask = self
                .event_map
                .iter()
                .map(|e| !e.event.is_contact())
                .collect();
            solver = solver.event_mask(mask);
        }
        let mut recorder = Recorder {
            train: self,
            out: &mut out,
            t_start: sim.t_start,
            t_end: sim.t_end,
            dt,
            next: 1,
            last,
            buf: vec![0.0; y0.len()],
        };
        let solution = solver.solve(self, sim.t_start, &y0, sim.t_end, &mut recorder)?;
        out.stats = solution.stats;
        for m in &mut out.meshes {
            m.set_stats(solution.stats);
        }
        Ok(out)
    }
}
