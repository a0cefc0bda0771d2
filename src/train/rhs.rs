//! The train's right-hand side, written for speed: every constant resolved when the train
//! is built ([`Step`]), the rotors' speeds computed once per evaluation, the lateral
//! forces accumulated in place in the derivative, and the rotor buffers on the stack for
//! trains of up to [`STACK_ROTORS`] rotors (the thread's scratch space above that).
//!
//! The arithmetic is the pair's, operation for operation, so that a two-gear train's
//! right-hand side equals [`GearPair`](crate::GearPair)'s bit for bit
//! (`tests/train/reduction.rs`).

use super::model::{Edge, GearTrain, MeshData, Rotor, TreeEdge};
use crate::pair::PinionDrive;

/// Trains with at most this many rotors keep the right-hand side's buffers on the stack.
pub(crate) const STACK_ROTORS: usize = 8;

/// A tree edge reduced to the constants the right-hand side needs.
///
/// The child's speed (or deviation) is `(k * parent + s * v) * inv` for the edge's rate
/// `v`; the edge's relative acceleration is `c[1] * alpha[r[1]] - c[0] * alpha[r[0]]`;
/// the child rotor's drag is `drag + viscous * omega` and its acceleration
/// `torque * inv_inertia`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Step {
    pub(crate) parent: usize,
    pub(crate) child: usize,
    pub(crate) k: f64,
    pub(crate) s: f64,
    pub(crate) inv: f64,
    pub(crate) r: [usize; 2],
    pub(crate) c: [f64; 2],
    pub(crate) drag: f64,
    pub(crate) viscous: f64,
    pub(crate) inv_inertia: f64,
}

impl Step {
    /// The step of tree edge `e`.
    pub(crate) fn new(e: &TreeEdge, meshes: &[MeshData], rotors: &[Rotor]) -> Self {
        let (parent, child) = (e.parent, e.child);
        let (drag, viscous) = (rotors[child].drag_torque, rotors[child].viscous_drag);
        let inv_inertia = rotors[child].inv_inertia;
        match e.edge {
            Edge::Mesh {
                mesh,
                child_is_gear,
            } => {
                let m = &meshes[mesh];
                let (k, s, inv) = if child_is_gear {
                    (m.rpb, 1.0, m.inv_rgb)
                } else {
                    (m.rgb, -1.0, m.inv_rpb)
                };
                Self {
                    parent,
                    child,
                    k,
                    s,
                    inv,
                    r: m.rotors,
                    c: [m.rpb, m.rgb],
                    drag,
                    viscous,
                    inv_inertia,
                }
            }
            Edge::Twist { .. } => Self {
                parent,
                child,
                k: 1.0,
                s: 1.0,
                inv: 1.0,
                r: [parent, child],
                c: [1.0, 1.0],
                drag,
                viscous,
                inv_inertia,
            },
        }
    }
}

/// The rotor buffers of one evaluation: speeds, torques (then accelerations) and, with
/// loops, the deviations from the rigid kinematics and their rates.
struct Rotors<'a> {
    omega: &'a mut [f64],
    torque: &'a mut [f64],
    eps: &'a mut [f64],
    eps_rate: &'a mut [f64],
}

/// The state split for the meshes: all positions and rates, and the lateral bodies' `X`,
/// `Y` and their rates.
struct State<'a> {
    pos: &'a [f64],
    vel: &'a [f64],
    px: &'a [f64],
    py: &'a [f64],
    vx: &'a [f64],
    vy: &'a [f64],
}

impl GearTrain {
    /// The right-hand side (see [`OdeSystem::rhs`](crate::ode::OdeSystem::rhs)).
    ///
    /// # Panics
    /// If `y` or `dydt` is not of the state's length.
    #[inline]
    pub(crate) fn rhs_fast(&self, t: f64, y: &[f64], dydt: &mut [f64]) {
        let nr = self.rotors.len();
        if nr <= STACK_ROTORS && !self.has_loops {
            // The common case: a tree of a few rotors.
            let mut buf = [[0.0; STACK_ROTORS]; 2];
            let [omega, torque] = &mut buf;
            let b = Rotors {
                omega: &mut omega[..nr],
                torque: &mut torque[..nr],
                eps: &mut [],
                eps_rate: &mut [],
            };
            self.rhs_with::<false>(t, y, dydt, b);
        } else {
            self.rhs_general(t, y, dydt);
        }
    }

    /// The right-hand side of a train with loops or with many rotors, kept out of line so
    /// that the common case stays small.
    #[inline(never)]
    fn rhs_general(&self, t: f64, y: &[f64], dydt: &mut [f64]) {
        let nr = self.rotors.len();
        if nr <= STACK_ROTORS {
            let mut buf = [[0.0; STACK_ROTORS]; 4];
            let [omega, torque, eps, eps_rate] = &mut buf;
            let b = Rotors {
                omega: &mut omega[..nr],
                torque: &mut torque[..nr],
                eps: &mut eps[..nr],
                eps_rate: &mut eps_rate[..nr],
            };
            self.rhs_with::<true>(t, y, dydt, b);
        } else {
            self.with_scratch(|s| {
                let b = Rotors {
                    omega: &mut s.omega,
                    torque: &mut s.torque,
                    eps: &mut s.eps,
                    eps_rate: &mut s.eps_rate,
                };
                if self.has_loops {
                    self.rhs_with::<true>(t, y, dydt, b);
                } else {
                    self.rhs_with::<false>(t, y, dydt, b);
                }
            });
        }
    }

    /// The right-hand side with every entry of `b` to be overwritten; `LOOPS` if some mesh or segment closes
    /// a loop (then `b.eps`, `b.eps_rate` hold one entry per rotor).
    #[inline(always)]
    fn rhs_with<const LOOPS: bool>(&self, t: f64, y: &[f64], dydt: &mut [f64], b: Rotors<'_>) {
        let n = self.positions;
        assert!(y.len() == 2 * n && dydt.len() == 2 * n, "state length");
        let (ne, nl) = (self.edges.len(), self.lateral.len());
        let (pos, vel) = y.split_at(n);
        let (dp, dv) = dydt.split_at_mut(n);
        let (theta0, omega0, alpha0) = self.root_kinematics(t, y);
        let mut r = b;
        let root = &self.rotors[self.root];
        self.rotor_speeds::<LOOPS>(omega0, pos, vel, &mut r);
        // The lateral forces accumulate in their accelerations' places, the bearings'
        // first.
        let (dv_rot, dv_lat) = dv.split_at_mut(ne);
        let (fx, rest) = dv_lat.split_at_mut(nl);
        let fy = &mut rest[..nl];
        let (px, py) = (&pos[ne..ne + nl], &pos[ne + nl..ne + 2 * nl]);
        let (vx, vy) = (&vel[ne..ne + nl], &vel[ne + nl..ne + 2 * nl]);
        for (l, b) in self.lateral.iter().enumerate() {
            fx[l] = -(b.stiffness[0] * px[l] + b.damping[0] * vx[l]);
            fy[l] = -(b.stiffness[1] * py[l] + b.damping[1] * vy[l]);
        }
        let state = State {
            pos,
            vel,
            px,
            py,
            vx,
            vy,
        };
        for m in &self.meshes {
            self.add_mesh::<LOOPS>(m, theta0, &state, &mut r, fx, fy);
        }
        let Rotors {
            omega: _,
            torque,
            eps,
            eps_rate,
        } = r;
        for tw in &self.twists {
            let [a, b] = tw.rotors;
            let (phi, rate) = match tw.tree {
                Some(k) => (pos[k], vel[k]),
                None if LOOPS => (eps[b] - eps[a], eps_rate[b] - eps_rate[a]),
                None => unreachable!("a loop segment in a train without loops"),
            };
            let load = tw.stiffness * phi + tw.damping * rate;
            torque[a] += load;
            torque[b] -= load;
        }
        // The accelerations in place of the torques, parents before children, and each
        // edge's relative acceleration; a driving torque joins the drive rotor's loads
        // before the division, as in the pair.
        let alpha = torque;
        alpha[self.root] = match &self.drive {
            PinionDrive::Prescribed(_) => alpha0,
            PinionDrive::Torque(tp) => (alpha[self.root] + tp(t)) * root.inv_inertia,
        };
        for (i, st) in self.steps.iter().enumerate() {
            alpha[st.child] *= st.inv_inertia;
            dv_rot[i] = st.c[1] * alpha[st.r[1]] - st.c[0] * alpha[st.r[0]];
        }
        for (b, (fx, fy)) in self.lateral.iter().zip(fx.iter_mut().zip(fy.iter_mut())) {
            *fx *= b.inv_mass;
            *fy *= b.inv_mass;
        }
        dp.copy_from_slice(vel);
        if let PinionDrive::Torque(_) = self.drive {
            dv[n - 1] = alpha[self.root];
        }
    }

    /// Adds mesh `m`'s contact and friction into the rotor torques and the lateral forces.
    #[inline(always)]
    fn add_mesh<const LOOPS: bool>(
        &self,
        m: &MeshData,
        theta0: f64,
        s: &State<'_>,
        r: &mut Rotors<'_>,
        fx: &mut [f64],
        fy: &mut [f64],
    ) {
        let [ex, ey] = m.frame;
        // Global `[X_p, X_g, Y_p, Y_g]` and their rates.
        let mut lat = [0.0; 4];
        let mut lat_v = [0.0; 4];
        for role in 0..2 {
            if let Some(l) = m.lateral[role] {
                (lat[role], lat[2 + role]) = (s.px[l], s.py[l]);
                (lat_v[role], lat_v[2 + role]) = (s.vx[l], s.vy[l]);
            }
        }
        let [rp, rg] = m.rotors;
        let (z, zdot) = match m.tree {
            Some(k) => (s.pos[k], s.vel[k]),
            None if LOOPS => (
                m.rgb * r.eps[rg] - m.rpb * r.eps[rp],
                m.rgb * r.eps_rate[rg] - m.rpb * r.eps_rate[rp],
            ),
            None => unreachable!("a loop mesh in a train without loops"),
        };
        let mut gap = [0.0; 2];
        let mut rate = [0.0; 2];
        for f in 0..2 {
            let g = &m.gap_gradient[f];
            gap[f] = -z + g[0] * lat[0] + g[1] * lat[1] + g[2] * lat[2] + g[3] * lat[3];
            rate[f] = -zdot + g[0] * lat_v[0] + g[1] * lat_v[1] + g[2] * lat_v[2] + g[3] * lat_v[3];
        }
        // The mesh-frame lateral rates, which only friction reads.
        let mut local = [0.0; 4];
        if m.pair.has_friction {
            for role in 0..2 {
                let (u, w) = (lat_v[role], lat_v[2 + role]);
                local[role] = ex[0] * u + ex[1] * w;
                local[2 + role] = ey[0] * u + ey[1] * w;
            }
        }
        let qdot = [
            r.omega[rp],
            r.omega[rg],
            local[0],
            local[1],
            local[2],
            local[3],
        ];
        let angle = m.angle_ratio * theta0 + m.phase_angle;
        let mut f = [0.0; 6];
        m.pair.mesh_into(angle, gap, rate, &qdot, false, &mut f);
        r.torque[rp] += f[0];
        r.torque[rg] += f[1];
        for role in 0..2 {
            if let Some(l) = m.lateral[role] {
                let (a, c) = (f[2 + role], f[4 + role]);
                fx[l] += a * ex[0] + c * ey[0];
                fy[l] += a * ex[1] + c * ey[1];
            }
        }
    }

    /// Every rotor's speed (and, with loops, deviation) from the drive's speed `omega0`,
    /// and its drag as the first of its loads.
    #[inline(always)]
    fn rotor_speeds<const LOOPS: bool>(
        &self,
        omega0: f64,
        pos: &[f64],
        vel: &[f64],
        r: &mut Rotors<'_>,
    ) {
        let root = &self.rotors[self.root];
        r.omega[self.root] = omega0;
        r.torque[self.root] = -(root.drag_torque + root.viscous_drag * omega0);
        for (i, st) in self.steps.iter().enumerate() {
            let (q, v) = (pos[i], vel[i]);
            let w = (st.k * r.omega[st.parent] + st.s * v) * st.inv;
            r.omega[st.child] = w;
            r.torque[st.child] = -(st.drag + st.viscous * w);
            if LOOPS {
                r.eps[st.child] = (st.k * r.eps[st.parent] + st.s * q) * st.inv;
                r.eps_rate[st.child] = (st.k * r.eps_rate[st.parent] + st.s * v) * st.inv;
            }
        }
    }
}
