//! The train's right-hand side, written for speed: every constant resolved when the train
//! is built ([`Step`]), the rotors' speeds computed once per evaluation, and one of three
//! kernels chosen for the train's size ([`Kernel`]):
//!
//! - trees of two or three rotors and at most [`SIZED_LATERAL`] laterally free bodies:
//!   [`rhs_sized`](GearTrain::rhs_sized), compiled for each size and drive kind, with the
//!   rotors and bodies in registers;
//! - other trees of up to [`STACK_ROTORS`] rotors: the lateral forces accumulated in place
//!   in the derivative and the rotor buffers on the stack;
//! - trains with loops (then with the rotors' deviations from the rigid kinematics) or
//!   with more than [`STACK_ROTORS`] rotors (then in the thread's scratch space): the
//!   same code.
//!
//! The arithmetic is the pair's, operation for operation, so that a two-gear train's
//! right-hand side equals [`GearPair`](crate::GearPair)'s bit for bit
//! (`tests/train/reduction.rs`, `tests/train/random.rs`); the sized kernel agrees with the
//! stack-buffer one to rounding (the test at the end of this file).

use super::model::{Edge, GearTrain, MeshData, Rotor, TreeEdge};
use crate::pair::PinionDrive;

/// Trains with at most this many rotors keep the right-hand side's buffers on the stack.
pub(crate) const STACK_ROTORS: usize = 8;

/// Trees of at most this many laterally free bodies (and two or three rotors) have a
/// right-hand side compiled for their size.
pub(crate) const SIZED_LATERAL: usize = 3;

/// The right-hand side a train uses, chosen for its size and shape when it is built.
#[derive(Clone, Copy)]
pub(crate) struct Kernel {
    rhs: fn(&GearTrain, f64, &[f64], &mut [f64]),
    /// Which one it is (shown by `GearTrain`'s `Debug`).
    pub(crate) kind: KernelKind,
}

/// Which of the right-hand sides a train uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) enum KernelKind {
    /// [`GearTrain::rhs_sized`] for `rotors` rotors and `lateral` laterally free bodies.
    Sized { rotors: usize, lateral: usize },
    /// The stack-buffer tree kernel.
    Tree,
    /// The kernel for loops or many rotors.
    General,
}

impl Kernel {
    /// The right-hand side of a train of `rotors` rotors and `lateral` laterally free
    /// bodies, with loops or without, driven by a torque or by a prescribed motion.
    pub(crate) fn choose(rotors: usize, lateral: usize, loops: bool, torque: bool) -> Self {
        macro_rules! sized {
            ($r:literal, $l:literal) => {
                Self {
                    rhs: if torque {
                        GearTrain::rhs_sized::<$r, $l, true>
                    } else {
                        GearTrain::rhs_sized::<$r, $l, false>
                    },
                    kind: KernelKind::Sized {
                        rotors: $r,
                        lateral: $l,
                    },
                }
            };
        }
        let other = |rhs, kind| Self { rhs, kind };
        match (rotors, lateral, loops) {
            (2, 0, false) => sized!(2, 0),
            (2, 1, false) => sized!(2, 1),
            (2, 2, false) => sized!(2, 2),
            (2, 3, false) => sized!(2, 3),
            (3, 0, false) => sized!(3, 0),
            (3, 1, false) => sized!(3, 1),
            (3, 2, false) => sized!(3, 2),
            (3, 3, false) => sized!(3, 3),
            (r, _, false) if r <= STACK_ROTORS => other(GearTrain::rhs_tree, KernelKind::Tree),
            _ => other(GearTrain::rhs_general, KernelKind::General),
        }
    }
}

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
    /// What the edge is: a mesh or a shaft segment.
    pub(crate) edge: Edge,
    /// The parent rotor's slot in the sized right-hand side, where the drive rotor is slot
    /// 0 and the child of edge `i` is slot `i + 1`: at most `i`.
    pub(crate) parent_slot: usize,
    /// Whether the child rotor is `r[1]` (else `r[0]`).
    pub(crate) child_second: bool,
}

impl Step {
    /// The child's speed (or deviation) for the parent's `parent` and the edge's rate
    /// `rate`.
    #[inline(always)]
    fn child_value(&self, parent: f64, rate: f64) -> f64 {
        (self.k * parent + self.s * rate) * self.inv
    }

    /// The child rotor's drag load at speed `omega`.
    #[inline(always)]
    fn drag_at(&self, omega: f64) -> f64 {
        -(self.drag + self.viscous * omega)
    }

    /// The edge's relative acceleration from the accelerations of rotors `r[1]` and
    /// `r[0]`.
    #[inline(always)]
    fn edge_acceleration(&self, alpha1: f64, alpha0: f64) -> f64 {
        self.c[1] * alpha1 - self.c[0] * alpha0
    }

    /// The step of tree edge `e`, whose parent rotor has slot `parent_slot`.
    pub(crate) fn new(
        e: &TreeEdge,
        parent_slot: usize,
        meshes: &[MeshData],
        rotors: &[Rotor],
    ) -> Self {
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
                    edge: e.edge,
                    parent_slot,
                    child_second: child_is_gear,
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
                edge: e.edge,
                parent_slot,
                child_second: true,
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
        (self.kernel.rhs)(self, t, y, dydt);
    }

    /// The right-hand side of a tree of at most [`STACK_ROTORS`] rotors, its buffers on
    /// the stack.
    fn rhs_tree(&self, t: f64, y: &[f64], dydt: &mut [f64]) {
        let nr = self.rotors.len();
        let mut buf = [[0.0; STACK_ROTORS]; 2];
        let [omega, torque] = &mut buf;
        let b = Rotors {
            omega: &mut omega[..nr],
            torque: &mut torque[..nr],
            eps: &mut [],
            eps_rate: &mut [],
        };
        self.rhs_with::<false>(t, y, dydt, b);
    }

    /// The right-hand side of a tree of `R` rotors (`R - 1` edges) and `L` laterally free
    /// bodies, driven by a torque if `TORQUE` (else by a prescribed motion), with every
    /// length known to the compiler.
    ///
    /// The rotors are numbered by slot (the drive rotor 0, the child of edge `i` slot
    /// `i + 1`) so that the loops over the edges, unrolled, address the rotors' speeds
    /// and torques at fixed places, and each mesh's gap gradients are spread over all
    /// `L` bodies ([`MeshData::dense_gradient`]), so that without friction no body is
    /// looked up: the buffers stay in registers. The terms are those of
    /// [`rhs_with`](Self::rhs_with); three things differ by rounding only: the meshes'
    /// loads on each rotor and body are summed in the order of the tree edges (the
    /// shafts' after them, as there), a gap sums its lateral terms in the order of the
    /// bodies, and without friction the lateral forces are the normal forces times the
    /// global gap gradients rather than the mesh-frame forces turned to the global frame.
    /// (A non-finite state of one body then reaches every body's derivative, where the
    /// other kernels keep it to the meshes that body is in.)
    #[inline(never)]
    fn rhs_sized<const R: usize, const L: usize, const TORQUE: bool>(
        &self,
        t: f64,
        y: &[f64],
        dydt: &mut [f64],
    ) {
        let ne = R - 1;
        let rates = ne + 2 * L;
        // The state's length follows from the kernel's size.
        let n = rates + usize::from(TORQUE);
        debug_assert_eq!(n, self.positions);
        assert!(y.len() == 2 * n && dydt.len() == 2 * n, "state length");
        let (pos, vel) = y.split_at(n);
        let (q, v) = (&pos[..rates], &vel[..rates]);
        let steps = &self.steps[..ne];
        let lateral = &self.lateral[..L];
        let mut lat = [[0.0; L]; 4];
        lat[0].copy_from_slice(&q[ne..ne + L]);
        lat[1].copy_from_slice(&q[ne + L..]);
        lat[2].copy_from_slice(&v[ne..ne + L]);
        lat[3].copy_from_slice(&v[ne + L..]);
        let [px, py, vx, vy] = lat;
        let (theta0, omega0, alpha0) = match &self.drive {
            PinionDrive::Prescribed(m) if !TORQUE => m.kinematics(t),
            PinionDrive::Torque(_) if TORQUE => (pos[n - 1], vel[n - 1], 0.0),
            _ => unreachable!("the drive is not of the kernel's kind"),
        };
        let root = &self.rotors[self.root];
        let mut omega = [0.0; R];
        let mut torque = [0.0; R];
        omega[0] = omega0;
        torque[0] = -(root.drag_torque + root.viscous_drag * omega0);
        for (i, st) in steps.iter().enumerate() {
            let w = st.child_value(pick_upto(&omega, i, st.parent_slot), v[i]);
            omega[i + 1] = w;
            torque[i + 1] = st.drag_at(w);
        }
        let mut fx = [0.0; L];
        let mut fy = [0.0; L];
        for (l, b) in lateral.iter().enumerate() {
            fx[l] = -(b.stiffness[0] * px[l] + b.damping[0] * vx[l]);
            fy[l] = -(b.stiffness[1] * py[l] + b.damping[1] * vy[l]);
        }
        for (i, st) in steps.iter().enumerate() {
            let Edge::Mesh {
                mesh,
                child_is_gear,
            } = st.edge
            else {
                continue;
            };
            let m = &self.meshes[mesh];
            let friction = m.pair.has_friction;
            let d = &m.dense_gradient;
            let (z, zdot) = (q[i], v[i]);
            let mut gap = [-z; 2];
            let mut rate = [-zdot; 2];
            for f in 0..2 {
                // In the order `X_p, X_g, Y_p, Y_g` when the pinion's body comes first.
                for (axis, (p, u)) in [(&px, &vx), (&py, &vy)].into_iter().enumerate() {
                    for l in 0..L {
                        gap[f] += d[f][axis][l] * p[l];
                        rate[f] += d[f][axis][l] * u[l];
                    }
                }
            }
            // The mesh-frame lateral rates, which only friction reads.
            let mut local = [0.0; 4];
            if friction {
                for role in 0..2 {
                    if let Some(l) = m.lateral[role] {
                        (local[role], local[2 + role]) =
                            m.to_mesh_frame(pick(&vx, l), pick(&vy, l));
                    }
                }
            }
            let (w_child, w_parent) = (omega[i + 1], pick_upto(&omega, i, st.parent_slot));
            let (wp, wg) = if child_is_gear {
                (w_parent, w_child)
            } else {
                (w_child, w_parent)
            };
            let qdot = [wp, wg, local[0], local[1], local[2], local[3]];
            let angle = m.angle_ratio * theta0 + m.phase_angle;
            let mut f = [0.0; 6];
            let (normal, _) = m.pair.mesh_into(angle, gap, rate, &qdot, false, &mut f);
            let (t_child, t_parent) = if child_is_gear {
                (f[1], f[0])
            } else {
                (f[0], f[1])
            };
            torque[i + 1] += t_child;
            let t = pick_upto(&torque, i, st.parent_slot) + t_parent;
            put_upto(&mut torque, i, st.parent_slot, t);
            if friction {
                // Friction acts in the mesh frame: its forces turned to the global one.
                for role in 0..2 {
                    if let Some(l) = m.lateral[role] {
                        let (gx, gy) = m.to_global(f[2 + role], f[4 + role]);
                        let x = pick(&fx, l) + gx;
                        put(&mut fx, l, x);
                        let y = pick(&fy, l) + gy;
                        put(&mut fy, l, y);
                    }
                }
            } else {
                // Without friction the lateral forces are the normal forces along the
                // gap gradients, which are already global.
                for l in 0..L {
                    fx[l] += (0.0 - normal[0] * d[0][0][l]) - normal[1] * d[1][0][l];
                    fy[l] += (0.0 - normal[0] * d[0][1][l]) - normal[1] * d[1][1][l];
                }
            }
        }
        for (i, st) in steps.iter().enumerate() {
            if let Edge::Twist { twist } = st.edge {
                // A tree segment joins parent (its first rotor) to child.
                let tw = &self.twists[twist];
                let load = tw.stiffness * q[i] + tw.damping * v[i];
                let t = pick_upto(&torque, i, st.parent_slot) + load;
                put_upto(&mut torque, i, st.parent_slot, t);
                torque[i + 1] -= load;
            }
        }
        let alpha = &mut torque;
        alpha[0] = match &self.drive {
            PinionDrive::Torque(tp) if TORQUE => (alpha[0] + tp(t)) * root.inv_inertia,
            _ => alpha0,
        };
        let (dp, dv) = dydt.split_at_mut(n);
        for (i, st) in steps.iter().enumerate() {
            alpha[i + 1] *= st.inv_inertia;
            let (a_child, a_parent) = (alpha[i + 1], pick_upto(alpha, i, st.parent_slot));
            let (a1, a0) = if st.child_second {
                (a_child, a_parent)
            } else {
                (a_parent, a_child)
            };
            dv[i] = st.edge_acceleration(a1, a0);
        }
        for (l, b) in lateral.iter().enumerate() {
            dv[ne + l] = fx[l] * b.inv_mass;
            dv[ne + L + l] = fy[l] * b.inv_mass;
        }
        dp[..rates].copy_from_slice(v);
        if TORQUE {
            dp[n - 1] = vel[n - 1];
            dv[n - 1] = alpha[0];
        }
    }

    /// The right-hand side of a train with loops or with more than [`STACK_ROTORS`]
    /// rotors.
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
            dv_rot[i] = st.edge_acceleration(alpha[st.r[1]], alpha[st.r[0]]);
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
                (local[role], local[2 + role]) = m.to_mesh_frame(lat_v[role], lat_v[2 + role]);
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
                let (gx, gy) = m.to_global(f[2 + role], f[4 + role]);
                fx[l] += gx;
                fy[l] += gy;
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
            let w = st.child_value(r.omega[st.parent], v);
            r.omega[st.child] = w;
            r.torque[st.child] = st.drag_at(w);
            if LOOPS {
                r.eps[st.child] = st.child_value(r.eps[st.parent], q);
                r.eps_rate[st.child] = st.child_value(r.eps_rate[st.parent], v);
            }
        }
    }
}

/// `a[i]`, read with a comparison per entry so that a small array indexed by a value
/// known only at run time can stay in registers.
#[inline(always)]
fn pick<const N: usize>(a: &[f64; N], i: usize) -> f64 {
    pick_upto(a, N.saturating_sub(1), i)
}

/// `a[i]` for an `i` known to be at most `k`: with `k` a constant, only the first `k + 1`
/// entries are compared (none for `k = 0`).
#[inline(always)]
fn pick_upto<const N: usize>(a: &[f64; N], k: usize, i: usize) -> f64 {
    let mut x = a[0];
    for (j, &v) in a.iter().enumerate().take(k + 1).skip(1) {
        if j == i {
            x = v;
        }
    }
    x
}

/// `a[i] = x`, written with a comparison per entry (see [`pick`]).
#[inline(always)]
fn put<const N: usize>(a: &mut [f64; N], i: usize, x: f64) {
    put_upto(a, N.saturating_sub(1), i, x);
}

/// `a[i] = x` for an `i` known to be at most `k` (see [`pick_upto`]).
#[inline(always)]
fn put_upto<const N: usize>(a: &mut [f64; N], k: usize, i: usize, x: f64) {
    if k == 0 {
        a[0] = x;
        return;
    }
    for (j, v) in a.iter_mut().enumerate().take(k + 1) {
        if j == i {
            *v = x;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::KernelKind;
    use crate::train::{Body, GearTrain, Mesh, Segment, Shaft};
    use crate::{CoulombFriction, GearPair, PinionDrive, PrescribedMotion};

    /// How the third rotor (if any) joins the train `input` - `a` (`a2` rigidly on `a`'s
    /// shaft).
    #[derive(Debug, Clone, Copy)]
    enum Third {
        /// None: two rotors.
        None,
        /// `b` on `a`'s shaft through a torsional segment.
        Torsional,
        /// `b` meshing with `a2`, `a2` the pinion.
        Mesh,
        /// `b` meshing with `a2`, `b` the pinion (the child is the pinion).
        MeshChildPinion,
        /// `b` meshing with `input`, which is the pinion there if it is in its mesh with
        /// `a` (the drive rotor has two children).
        Fan,
        /// `input` turns `b` through a torsional segment and `b` meshes with `a` (the
        /// first tree edge a shaft).
        TwistFirst,
    }

    const THIRDS: [Third; 6] = [
        Third::None,
        Third::Torsional,
        Third::Mesh,
        Third::MeshChildPinion,
        Third::Fan,
        Third::TwistFirst,
    ];

    /// The train of shape `third`; `free` says which of `input`, `a`, `a2`, `b` move
    /// laterally (listed in the order `free_order` gives, so that a mesh may meet its
    /// bodies in either order); `swap` makes `a` the pinion of its mesh with the drive's
    /// rotor.
    fn small_train(
        third: Third,
        free: [bool; 4],
        reversed: bool,
        swap: bool,
        friction: bool,
        torque: bool,
    ) -> GearTrain {
        let friction = if friction {
            CoulombFriction::paper()
        } else {
            CoulombFriction::none()
        };
        let pair = GearPair::builder().friction(friction).build().unwrap();
        let body = |name: &str, inertia: f64, free: bool| {
            let b = Body::new(name, inertia).drag_torque(0.3).viscous_drag(2e-4);
            if free {
                b.lateral_each(0.7, [2e8, 1.1e8], [300.0, 150.0])
            } else {
                b
            }
        };
        let with_b = !matches!(third, Third::None);
        let mut bodies = vec![
            body("input", 1e-4, free[0]),
            body("a", 3e-4, free[1]),
            body("a2", 1e-4, free[2]),
        ];
        if with_b {
            bodies.push(body("b", 2e-4, free[3]));
        }
        if reversed {
            bodies.reverse();
        }
        let mut builder = GearTrain::builder();
        for b in bodies {
            builder = builder.body(b);
        }
        let first = if matches!(third, Third::TwistFirst) {
            "b"
        } else {
            "input"
        };
        let (p, g) = if swap { ("a", first) } else { (first, "a") };
        builder = builder.mesh(Mesh::from_pair(p, g, &pair).centre_line_angle(0.4));
        let shaft = Shaft::new("a").then(Segment::Rigid, "a2");
        let torsional = Segment::Torsional {
            stiffness: 3e4,
            damping: 0.02,
        };
        let second = |p: &str, g: &str| {
            Mesh::from_pair(p, g, &pair)
                .name_as("second")
                .centre_line_angle(-1.1)
        };
        builder = match third {
            Third::None => builder.shaft(shaft),
            Third::Torsional => builder.shaft(shaft.then(torsional, "b")),
            Third::Mesh => builder.shaft(shaft).mesh(second("a2", "b")),
            Third::MeshChildPinion => builder.shaft(shaft).mesh(second("b", "a2")),
            // `input` keeps its role (and its teeth) in its second mesh.
            Third::Fan if swap => builder.shaft(shaft).mesh(second("b", "input")),
            Third::Fan => builder.shaft(shaft).mesh(second("input", "b")),
            Third::TwistFirst => builder
                .shaft(shaft)
                .shaft(Shaft::new("input").then(torsional, "b")),
        };
        let drive = if torque {
            PinionDrive::torque(|t| 3.0 + 50.0 * t)
        } else {
            PrescribedMotion::new(100.0, 800.0, 30.0, 0.2)
                .unwrap()
                .into()
        };
        builder.drive("input", drive).build().unwrap()
    }

    /// SplitMix64: a deterministic stream of states, so that every shape gets the same
    /// kind of sampling.
    struct Stream(u64);

    impl Stream {
        /// A value uniform in `[-1, 1)`.
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^= z >> 31;
            (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        }
    }

    /// Every shape the sized kernel covers (two rotors, three joined by a shaft or a
    /// mesh, a child pinion, a drive rotor with two children, a shaft as the first edge;
    /// any bodies laterally free, in either order; either gear the pinion; with friction
    /// or without; prescribed or torque drive) uses it, and at states a few backlashes
    /// wide its right-hand side agrees with the stack-buffer kernel's to rounding.
    #[test]
    fn the_sized_kernel_agrees_with_the_general_one() {
        let mut stream = Stream(0x5eed);
        let mut sized_shapes = std::collections::HashSet::new();
        for third in THIRDS {
            for bits in 0..16u32 {
                let free = [0, 1, 2, 3].map(|i| bits & (1 << i) != 0);
                for flags in 0..16u32 {
                    let [reversed, swap, friction, torque] =
                        [0, 1, 2, 3].map(|i| flags & (1 << i) != 0);
                    let train = small_train(third, free, reversed, swap, friction, torque);
                    let (nr, nl) = (train.rotors.len(), train.lateral.len());
                    let expected = if nr <= 3 && nl <= 3 {
                        KernelKind::Sized {
                            rotors: nr,
                            lateral: nl,
                        }
                    } else {
                        KernelKind::Tree
                    };
                    assert_eq!(train.kernel.kind, expected, "{third:?} {free:?}");
                    if expected == KernelKind::Tree {
                        continue;
                    }
                    sized_shapes.insert((expected, torque));
                    check_against_tree(&train, &mut stream, torque);
                }
            }
        }
        // Every instantiation was reached: R = 2, 3 with L = 0..=3, both drive kinds.
        assert_eq!(sized_shapes.len(), 16, "{sized_shapes:?}");
    }

    /// The sized and the stack-buffer right-hand sides of `train` at three states: each
    /// block of the derivative (position rates, edge accelerations, `X`, `Y`
    /// accelerations, the drive's acceleration) to 1e-12 of its largest entry.
    fn check_against_tree(train: &GearTrain, stream: &mut Stream, torque: bool) {
        let n = train.positions();
        let eta = train.mesh_pair(0).half_backlash();
        let (ne, nl) = (train.edges.len(), train.lateral.len());
        for _ in 0..3 {
            // Relative coordinates a few backlashes wide (both flanks visited), lateral
            // motion of micrometres, rates to match.
            let y: Vec<f64> = (0..2 * n)
                .map(|i| stream.next() * if i < n { 3.0 * eta } else { 3.0 })
                .collect();
            let t = 0.05 * (stream.next() + 1.0);
            let mut sized = vec![0.0; 2 * n];
            let mut general = vec![0.0; 2 * n];
            train.rhs_fast(t, &y, &mut sized);
            train.rhs_tree(t, &y, &mut general);
            let lat = n + ne;
            let mut blocks = vec![(0, n), (n, lat), (lat, lat + nl), (lat + nl, lat + 2 * nl)];
            if torque {
                blocks.push((2 * n - 1, 2 * n));
            }
            for (a, b) in blocks {
                let scale = general[a..b].iter().fold(0.0f64, |m, v| m.max(v.abs()));
                for i in a..b {
                    assert!(
                        (sized[i] - general[i]).abs() <= 1e-12 * scale,
                        "entry {i}: {} against {} (scale {scale:e})",
                        sized[i],
                        general[i]
                    );
                }
            }
        }
    }
}
