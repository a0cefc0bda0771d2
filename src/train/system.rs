//! `GearTrain` as an [`OdeSystem`]: the right-hand side, the contact events of every
//! flank of every mesh and the stop times of every mesh's force-law jumps.

use std::f64::consts::PI;

use super::model::{GearTrain, Scratch};
use crate::contact::ContactLaw;
use crate::geometry::Flank;
use crate::ode::{Direction, OdeSystem};
use crate::pair::{PairEvent, PinionDrive};

impl GearTrain {
    /// Every rotor's acceleration and every lateral body's force from the loads in the
    /// scratch space (the drive rotor's from its prescribed `alpha0` or its torque).
    #[inline]
    pub(crate) fn accelerations(&self, t: f64, alpha0: f64, s: &mut Scratch) {
        for (r, rotor) in self.rotors.iter().enumerate() {
            s.alpha[r] = s.torque[r] * rotor.inv_inertia;
        }
        s.alpha[self.root] = match &self.drive {
            PinionDrive::Prescribed(_) => alpha0,
            PinionDrive::Torque(tp) => {
                (s.torque[self.root] + tp(t)) * self.rotors[self.root].inv_inertia
            }
        };
    }
}

impl OdeSystem<f64> for GearTrain {
    fn dim(&self) -> usize {
        2 * self.positions
    }

    fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]) {
        self.rhs_fast(t, y, dydt);
    }

    /// The constant-coefficient linear terms: every position's rate and the bearing
    /// springs and dampers of every laterally free body, in both global directions (the
    /// stiff terms, `docs/theory.md` section 11). The meshes, shafts, drag and drive stay
    /// in the non-linear rest.
    fn linear_part(&self, l: &mut [f64]) -> bool {
        let n = self.positions;
        let dim = 2 * n;
        for i in 0..n {
            l[i * dim + n + i] = 1.0;
        }
        let (ne, nl) = (self.edges.len(), self.lateral.len());
        for (k, b) in self.lateral.iter().enumerate() {
            for d in 0..2 {
                let j = ne + d * nl + k;
                l[(n + j) * dim + j] = -b.stiffness[d] * b.inv_mass;
                l[(n + j) * dim + n + j] = -b.damping[d] * b.inv_mass;
            }
        }
        true
    }

    fn event_count(&self) -> usize {
        self.event_map.len()
    }

    fn events(&self, t: f64, y: &[f64], g: &mut [f64]) {
        self.with_scratch(|s| {
            self.rotor_kinematics(t, y, s);
            let mut i = 0;
            // Contact boundaries, mesh by mesh, in the order of the event map.
            for (m, mesh) in self.meshes.iter().enumerate() {
                let k = self.mesh_kinematics(m, y, s);
                let law = &mesh.pair.contact;
                for flank in Flank::BOTH {
                    let u = law.penetration(flank, k.gap[flank.index()]);
                    for b in &mesh.pair.boundaries {
                        g[i] = u - b;
                        i += 1;
                    }
                }
            }
            // Jumps under a torque drive.
            for e in &self.event_map[i..] {
                if let PairEvent::Jump { flank, index } = e.event {
                    let mesh = &self.meshes[e.mesh];
                    let angle =
                        self.rotors[mesh.rotors[0]].ratio * s.theta[self.root] + mesh.phase_angle;
                    let phase = mesh.pair.jumps[flank.index()][index];
                    g[i] = (PI * (angle - phase) / mesh.pair.period).sin();
                }
                i += 1;
            }
        });
    }

    fn event_direction(&self, _index: usize) -> Direction {
        Direction::Either
    }

    /// Every mesh's force-law jumps under a prescribed drive: the mesh's stiffness angle
    /// is its pinion's rigid kinematic angle, `ratio_p theta_drive(t) + phase theta_m`, a
    /// known function of time (`docs/theory.md` section 11).
    fn stop_times(&self, t0: f64, t_end: f64, limit: usize, out: &mut Vec<f64>) {
        if let PinionDrive::Prescribed(motion) = &self.drive {
            for mesh in &self.meshes {
                let ratio = self.rotors[mesh.rotors[0]].ratio;
                for jumps in &mesh.pair.jumps {
                    for &jump in jumps {
                        motion.crossing_times(
                            (jump - mesh.phase_angle) / ratio,
                            mesh.pair.period / ratio,
                            t0,
                            t_end,
                            limit,
                            out,
                        );
                    }
                }
            }
        }
    }
}
