//! `GearPair` as an [`OdeSystem`]: the right-hand side, the event functions and the
//! stop times of the stiffness jumps.

use std::f64::consts::PI;

use super::drive::PinionDrive;
use super::layout::PairEvent;
use super::model::GearPair;
use crate::contact::ContactLaw;
use crate::geometry::Flank;
use crate::ode::{Direction, OdeSystem};

impl OdeSystem<f64> for GearPair {
    fn dim(&self) -> usize {
        2 * self.positions()
    }

    fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]) {
        let n = self.positions();
        // One bounds check each; the rest indexes fixed-size arrays.
        let p: [f64; 5] = y[..5].try_into().expect("state length");
        let v: [f64; 5] = y[n..n + 5].try_into().expect("state length");
        let (theta_p, omega_p, alpha_p) = match &self.drive {
            PinionDrive::Prescribed(m) => m.kinematics(t),
            PinionDrive::Torque(_) => (y[5], y[11], 0.0),
        };
        let omega_g = (v[0] + self.rpb * omega_p) * self.inv_rgb;
        let qdot = [omega_p, omega_g, v[1], v[2], v[3], v[4]];
        let mut gap = [0.0; 2];
        let mut rate = [0.0; 2];
        for f in 0..2 {
            let g = &self.gradient[f];
            gap[f] = -p[0] + g[2] * p[1] + g[3] * p[2] + g[4] * p[3] + g[5] * p[4];
            rate[f] = -v[0] + g[2] * v[1] + g[3] * v[2] + g[4] * v[3] + g[5] * v[4];
        }
        let mut force = [0.0; 6];
        self.mesh_into(theta_p, gap, rate, &qdot, false, &mut force);
        let lateral = [p[1], p[2], p[3], p[4]];
        self.add_supports(&lateral, &qdot, &mut force);

        let alpha_g = force[1] * self.inv_inertia[1];
        let alpha_p = match &self.drive {
            PinionDrive::Prescribed(_) => alpha_p,
            PinionDrive::Torque(tp) => (force[0] + tp(t)) * self.inv_inertia[0],
        };
        let (dp, dv) = dydt.split_at_mut(n);
        dp[..5].copy_from_slice(&v);
        if n == 6 {
            dp[5] = y[11];
        }
        dv[0] = self.rgb * alpha_g - self.rpb * alpha_p;
        dv[1] = force[2] * self.inv_mass[0];
        dv[2] = force[3] * self.inv_mass[1];
        dv[3] = force[4] * self.inv_mass[0];
        dv[4] = force[5] * self.inv_mass[1];
        if n == 6 {
            dv[5] = alpha_p;
        }
    }

    /// The constant-coefficient linear terms: every position's rate, the bearing springs
    /// and dampers on the four lateral motions and the gear's shaft damping on the lag's
    /// rate (see docs/theory.md, section 12). The mesh, friction, drag and drive stay in
    /// the non-linear rest.
    fn linear_part(&self, l: &mut [f64]) -> bool {
        let n = self.positions();
        let dim = 2 * n;
        for i in 0..n {
            l[i * dim + n + i] = 1.0;
        }
        let inv_mass = [self.inv_mass[0], self.inv_mass[1]];
        for j in 0..4 {
            let (row, m) = ((n + 1 + j) * dim, inv_mass[j % 2]);
            l[row + 1 + j] = -self.bearing_stiffness[j] * m;
            l[row + n + 1 + j] = -self.bearing_damping[j] * m;
        }
        l[n * dim + n] = -self.shaft_damping * self.inv_inertia[1];
        true
    }

    fn event_count(&self) -> usize {
        self.event_map.len()
    }

    fn events(&self, t: f64, y: &[f64], g: &mut [f64]) {
        let (mut gap, rate) = self.gaps_from_state(y);
        if let Some(te) = &self.transmission_error {
            let (angle, speed) = self.pinion(t, y);
            gap = te.adjust(angle, speed, gap, rate).0;
        }
        let u = Flank::BOTH.map(|flank| self.contact.penetration(flank, gap[flank.index()]));
        let theta_p = match self.drive {
            PinionDrive::Torque(_) => self.pinion(t, y).0,
            PinionDrive::Prescribed(_) => 0.0,
        };
        for (g, event) in g.iter_mut().zip(&self.event_map) {
            *g = match *event {
                PairEvent::Contact { flank, boundary } => {
                    u[flank.index()] - self.boundaries[boundary]
                }
                PairEvent::Jump { flank, index } => {
                    let phase = self.jumps[flank.index()][index];
                    (PI * (theta_p - phase) / self.period).sin()
                }
            };
        }
    }

    fn event_direction(&self, _index: usize) -> Direction {
        Direction::Either
    }

    /// The stiffness jumps (and, with friction, tooth-pair entries and exits) under
    /// prescribed motion, in time order per jump phase, computed only until `out` holds
    /// `limit` times (the solve would need more steps than its budget).
    fn stop_times(&self, t0: f64, t_end: f64, limit: usize, out: &mut Vec<f64>) {
        if let PinionDrive::Prescribed(m) = &self.drive {
            for jumps in &self.jumps {
                for &phase in jumps {
                    m.crossing_times(phase, self.period, t0, t_end, limit, out);
                }
            }
        }
    }
}
