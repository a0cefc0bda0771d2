//! The mesh graph of a train under construction: rotors from the rigid segments, the
//! bodies' checks, rotation senses and kinematic ratios along a spanning tree, the
//! loops' consistency and the meshing phases.

use std::collections::VecDeque;

use super::builder::GearTrainBuilder;
use super::model::{Edge, MeshData, TreeEdge, Twist};
use super::phase::{MeshOnGear, relative_phase};
use super::rhs::SIZED_LATERAL;
use super::spec::{MeshPhase, Segment};
use crate::error::{Error, Result};
use crate::pair::GearPair;

/// Union-find root of `i`.
fn find(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

/// An edge of the rotor graph: a mesh or a torsional segment, with its rotors.
#[derive(Debug, Clone, Copy)]
pub(super) enum GraphEdge {
    Mesh(usize),
    Twist(usize),
}

impl GearTrainBuilder {
    pub(super) fn check_bodies(&self) -> Result<()> {
        for (i, b) in self.bodies.iter().enumerate() {
            if self.bodies[..i].iter().any(|o| o.name == b.name) {
                return Err(Error::invalid(
                    "body",
                    b.name.as_str(),
                    "two bodies share this name",
                ));
            }
            if !(b.inertia > 0.0 && b.inertia.is_finite() && (1.0 / b.inertia).is_normal()) {
                return Err(Error::invalid(
                    "body.inertia",
                    b.inertia,
                    format!("of body `{}` must be finite and positive [kg m^2]", b.name),
                ));
            }
            if !b.drag_torque.is_finite() {
                return Err(Error::invalid(
                    "body.drag_torque",
                    b.drag_torque,
                    format!("of body `{}` must be finite [N m]", b.name),
                ));
            }
            if !(b.viscous_drag >= 0.0 && b.viscous_drag.is_finite()) {
                return Err(Error::invalid(
                    "body.viscous_drag",
                    b.viscous_drag,
                    format!(
                        "of body `{}` must be finite and non-negative [N m s/rad]",
                        b.name
                    ),
                ));
            }
            if let Some(l) = &b.lateral {
                if !(l.mass > 0.0 && l.mass.is_finite() && (1.0 / l.mass).is_normal()) {
                    return Err(Error::invalid(
                        "body.mass",
                        l.mass,
                        format!("of body `{}` must be finite and positive [kg]", b.name),
                    ));
                }
                for d in 0..2 {
                    if !(l.stiffness[d] > 0.0 && (l.stiffness[d] / l.mass).is_finite()) {
                        return Err(Error::invalid(
                            "body.bearing_stiffness",
                            l.stiffness[d],
                            format!("of body `{}` must be finite and positive [N/m]", b.name),
                        ));
                    }
                    if !(l.damping[d] >= 0.0 && (l.damping[d] / l.mass).is_finite()) {
                        return Err(Error::invalid(
                            "body.bearing_damping",
                            l.damping[d],
                            format!(
                                "of body `{}` must be finite and non-negative [N s/m]",
                                b.name
                            ),
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// Rotors from the rigid segments, and the torsional segments between bodies.
    pub(super) fn rotors(&self) -> Result<(Vec<usize>, Vec<Twist>)> {
        let nb = self.bodies.len();
        let mut parent: Vec<usize> = (0..nb).collect();
        let mut on_shaft: Vec<Option<usize>> = vec![None; nb];
        let mut twists = Vec::new();
        for (s, shaft) in self.shafts.iter().enumerate() {
            let ids = shaft
                .bodies
                .iter()
                .map(|n| self.body_index(n, "shaft.body"))
                .collect::<Result<Vec<_>>>()?;
            for &b in &ids {
                if on_shaft[b].is_some() {
                    return Err(Error::invalid(
                        "shaft.body",
                        self.bodies[b].name.as_str(),
                        format!(
                            "this body is on two shafts (or twice on shaft {s}): a body sits on one shaft"
                        ),
                    ));
                }
                on_shaft[b] = Some(s);
            }
            for (k, seg) in shaft.segments.iter().enumerate() {
                let (a, b) = (ids[k], ids[k + 1]);
                match *seg {
                    Segment::Rigid => {
                        let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
                        parent[rb] = ra;
                    }
                    Segment::Torsional { stiffness, damping } => {
                        if !(stiffness > 0.0 && stiffness.is_finite()) {
                            return Err(Error::invalid(
                                "shaft.stiffness",
                                stiffness,
                                "must be finite and positive [N m/rad]",
                            ));
                        }
                        if !(damping >= 0.0 && damping.is_finite()) {
                            return Err(Error::invalid(
                                "shaft.damping",
                                damping,
                                "must be finite and non-negative [N m s/rad]",
                            ));
                        }
                        twists.push(Twist {
                            rotors: [0, 0],
                            bodies: [a, b],
                            stiffness,
                            damping,
                            tree: None,
                        });
                    }
                }
            }
        }
        // Number the rotors in the order of their first body.
        let mut rotor_of_root = vec![usize::MAX; nb];
        let mut body_rotor = vec![0; nb];
        let mut count = 0;
        for (b, rotor) in body_rotor.iter_mut().enumerate() {
            let r = find(&mut parent, b);
            if rotor_of_root[r] == usize::MAX {
                rotor_of_root[r] = count;
                count += 1;
            }
            *rotor = rotor_of_root[r];
        }
        for tw in &mut twists {
            tw.rotors = tw.bodies.map(|b| body_rotor[b]);
        }
        Ok((body_rotor, twists))
    }

    /// Adjacency of the rotor graph: per rotor, its edges and the rotor at the other end.
    pub(super) fn graph(
        &self,
        mesh_bodies: &[[usize; 2]],
        body_rotor: &[usize],
        twists: &[Twist],
        nr: usize,
    ) -> Vec<Vec<(GraphEdge, usize)>> {
        let mut adj = vec![Vec::new(); nr];
        for (i, [p, g]) in mesh_bodies.iter().enumerate() {
            let (a, b) = (body_rotor[*p], body_rotor[*g]);
            adj[a].push((GraphEdge::Mesh(i), b));
            adj[b].push((GraphEdge::Mesh(i), a));
        }
        for (i, tw) in twists.iter().enumerate() {
            let [a, b] = tw.rotors;
            adj[a].push((GraphEdge::Twist(i), b));
            adj[b].push((GraphEdge::Twist(i), a));
        }
        adj
    }

    /// Across `edge` towards rotor `b`: the sense factor, the speed ratio and the tree edge
    /// it would be.
    fn edge_step(
        &self,
        edge: GraphEdge,
        b: usize,
        mesh_bodies: &[[usize; 2]],
        body_rotor: &[usize],
    ) -> (f64, f64, Edge) {
        match edge {
            GraphEdge::Mesh(i) => {
                let geom = &self.meshes[i].geometry;
                let (rp, rg) = (geom.pinion_base_radius(), geom.gear_base_radius());
                let child_is_gear = body_rotor[mesh_bodies[i][1]] == b;
                let r = if child_is_gear { rp / rg } else { rg / rp };
                let tree_edge = Edge::Mesh {
                    mesh: i,
                    child_is_gear,
                };
                (-1.0, r, tree_edge)
            }
            GraphEdge::Twist(i) => (1.0, 1.0, Edge::Twist { twist: i }),
        }
    }

    /// Breadth-first from the drive's rotor: the rotation senses, the kinematic ratios and
    /// the tree edges (each owns a relative coordinate).
    #[allow(clippy::type_complexity)]
    pub(super) fn spanning_tree(
        &self,
        graph: &[Vec<(GraphEdge, usize)>],
        mesh_bodies: &[[usize; 2]],
        body_rotor: &[usize],
        twists: &mut [Twist],
        root: usize,
        nr: usize,
    ) -> Result<(Vec<f64>, Vec<f64>, Vec<TreeEdge>)> {
        let mut sense = vec![0.0; nr];
        let mut ratio = vec![0.0; nr];
        let mut used_mesh = vec![false; mesh_bodies.len()];
        let mut used_twist = vec![false; twists.len()];
        let mut edges = Vec::new();
        sense[root] = 1.0;
        ratio[root] = 1.0;
        let mut queue = VecDeque::from([root]);
        while let Some(a) = queue.pop_front() {
            for &(edge, b) in &graph[a] {
                let used = match edge {
                    GraphEdge::Mesh(i) => &mut used_mesh[i],
                    GraphEdge::Twist(i) => &mut used_twist[i],
                };
                if std::mem::replace(used, true) {
                    continue;
                }
                let (flip, r_ab, tree_edge) = self.edge_step(edge, b, mesh_bodies, body_rotor);
                if sense[b] == 0.0 {
                    sense[b] = flip * sense[a];
                    ratio[b] = ratio[a] * r_ab;
                    if let Edge::Twist { twist } = tree_edge {
                        twists[twist].rotors = [a, b];
                        twists[twist].bodies = if body_rotor[twists[twist].bodies[0]] == a {
                            twists[twist].bodies
                        } else {
                            [twists[twist].bodies[1], twists[twist].bodies[0]]
                        };
                    }
                    edges.push(TreeEdge {
                        edge: tree_edge,
                        parent: a,
                        child: b,
                    });
                    queue.push_back(b);
                } else if sense[b] != flip * sense[a] {
                    let name = match edge {
                        GraphEdge::Mesh(i) => self.meshes[i].name.as_str(),
                        GraphEdge::Twist(_) => "shaft",
                    };
                    return Err(Error::invalid(
                        "mesh",
                        name,
                        "closes a loop of the mesh graph with contradicting rotation senses (an odd number of external meshes around the loop)",
                    ));
                }
            }
        }
        if let Some(r) = (0..nr).find(|&r| sense[r] == 0.0) {
            let b = (0..self.bodies.len())
                .find(|&b| body_rotor[b] == r)
                .unwrap_or(0);
            return Err(Error::invalid(
                "body",
                self.bodies[b].name.as_str(),
                "is connected to the drive by no mesh or shaft",
            ));
        }
        Ok((sense, ratio, edges))
    }

    /// The meshes' models, frames and radii (phases and lateral indices come later).
    pub(super) fn mesh_data(
        &self,
        mesh_bodies: &[[usize; 2]],
        body_rotor: &[usize],
        sense: &[f64],
    ) -> Result<Vec<MeshData>> {
        let mut out: Vec<MeshData> = Vec::new();
        for (i, m) in self.meshes.iter().enumerate() {
            let mut builder = GearPair::builder()
                .geometry(m.geometry.clone())
                .contact(m.contact.clone())
                .friction(m.friction)
                .load_sharing(m.sharing.clone());
            if let Some(s) = &m.stiffness {
                builder = builder.stiffness(s.clone());
            }
            let pair = builder.build()?;
            let geom = &pair.geometry;
            // A gear in two meshes must have one tooth count and one base radius.
            for (role, &b) in mesh_bodies[i].iter().enumerate() {
                for (j, o) in out.iter().enumerate() {
                    for (orole, &ob) in o.bodies.iter().enumerate() {
                        if ob != b {
                            continue;
                        }
                        let teeth = |g: &crate::geometry::GearGeometry, r: usize| {
                            if r == 0 {
                                (g.pinion_teeth(), g.pinion_base_radius())
                            } else {
                                (g.gear_teeth(), g.gear_base_radius())
                            }
                        };
                        let (z1, r1) = teeth(geom, role);
                        let (z2, r2) = teeth(&o.pair.geometry, orole);
                        if z1 != z2 || (r1 - r2).abs() > 1e-12 * r1 {
                            return Err(Error::invalid(
                                "mesh",
                                m.name.as_str(),
                                format!(
                                    "body `{}` has {z1} teeth and base radius {r1} m here but {z2} teeth and {r2} m in mesh `{}`",
                                    self.bodies[b].name, self.meshes[j].name
                                ),
                            ));
                        }
                    }
                }
            }
            let alpha = geom.pressure_angle();
            let psi = m.centre_line_angle.unwrap_or(alpha);
            if !psi.is_finite() {
                return Err(Error::invalid(
                    "mesh.centre_line_angle",
                    psi,
                    "must be finite [rad]",
                ));
            }
            let rotors = mesh_bodies[i].map(|b| body_rotor[b]);
            let s = sense[rotors[0]];
            let (sin, cos) = (psi - s * alpha).sin_cos();
            let frame = [[cos, sin], [-s * sin, s * cos]];
            let (rpb, rgb) = (geom.pinion_base_radius(), geom.gear_base_radius());
            let gap_gradient = pair.gradient.map(|g| {
                let [ex, ey] = frame;
                [
                    g[2] * ex[0] + g[4] * ey[0],
                    g[3] * ex[0] + g[5] * ey[0],
                    g[2] * ex[1] + g[4] * ey[1],
                    g[3] * ex[1] + g[5] * ey[1],
                ]
            });
            out.push(MeshData {
                name: m.name.clone(),
                bodies: mesh_bodies[i],
                rotors,
                lateral: [None; 2],
                rpb,
                rgb,
                inv_rgb: 1.0 / rgb,
                inv_rpb: 1.0 / rpb,
                frame,
                gap_gradient,
                centre_line_angle: psi,
                phase: 0.0,
                phase_angle: 0.0,
                angle_ratio: 0.0,
                tree: None,
                dense_gradient: [[[0.0; SIZED_LATERAL]; 2]; 2],
                pair,
            });
        }
        Ok(out)
    }

    /// A loop mesh or twist must be kinematically consistent: the rigid motion closes it.
    pub(super) fn check_loops(
        &self,
        meshes: &[MeshData],
        twists: &[Twist],
        ratio: &[f64],
    ) -> Result<()> {
        for m in meshes.iter().filter(|m| m.tree.is_none()) {
            let (a, b) = (m.rpb * ratio[m.rotors[0]], m.rgb * ratio[m.rotors[1]]);
            if (a - b).abs() > 1e-9 * a {
                return Err(Error::invalid(
                    "mesh",
                    m.name.as_str(),
                    format!(
                        "closes a loop whose tooth ratios disagree: the rigid motion would need pitch-line speeds {a} and {b} m per drive radian"
                    ),
                ));
            }
        }
        for t in twists.iter().filter(|t| t.tree.is_none()) {
            let [a, b] = t.rotors;
            if (ratio[a] - ratio[b]).abs() > 1e-9 * ratio[a] {
                return Err(Error::invalid(
                    "shaft",
                    self.bodies[t.bodies[0]].name.as_str(),
                    "a torsional segment closes a loop whose rigid speeds differ at its two ends",
                ));
            }
        }
        Ok(())
    }

    /// Every mesh's phase: given ones first, then those computed from another mesh.
    pub(super) fn resolve_phases(
        &self,
        meshes: &mut [MeshData],
        body_rotor: &[usize],
        sense: &[f64],
    ) -> Result<()> {
        let mut known = vec![false; meshes.len()];
        for (i, m) in self.meshes.iter().enumerate() {
            if let MeshPhase::Given(f) = m.phase {
                if !f.is_finite() {
                    return Err(Error::invalid(
                        "mesh.phase",
                        f,
                        format!("of mesh `{}` must be finite [cycles]", m.name),
                    ));
                }
                meshes[i].phase = f - f.floor();
                known[i] = true;
            }
        }
        for _ in 0..meshes.len() {
            for (i, m) in self.meshes.iter().enumerate() {
                let MeshPhase::From(other) = &m.phase else {
                    continue;
                };
                if known[i] {
                    continue;
                }
                let j = self
                    .meshes
                    .iter()
                    .position(|o| &o.name == other)
                    .ok_or_else(|| {
                        Error::invalid(
                            "mesh.phase",
                            other.as_str(),
                            format!(
                                "mesh `{}` takes its phase from a mesh that does not exist",
                                m.name
                            ),
                        )
                    })?;
                if !known[j] {
                    continue;
                }
                let shared = meshes[i].bodies.iter().copied().find(|b| meshes[j].bodies.contains(b)).ok_or_else(|| Error::invalid("mesh.phase", other.as_str(), format!("mesh `{}` shares no gear with this mesh: its phase cannot be computed from it", m.name)))?;
                let on = |k: usize| {
                    let d = &meshes[k];
                    MeshOnGear {
                        geometry: &d.pair.geometry,
                        is_pinion: d.bodies[0] == shared,
                        centre_line_angle: d.centre_line_angle,
                    }
                };
                let delta = relative_phase(sense[body_rotor[shared]], &on(j), &on(i));
                let f = meshes[j].phase + delta;
                meshes[i].phase = f - f.floor();
                known[i] = true;
            }
        }
        if let Some(i) = known.iter().position(|k| !k) {
            return Err(Error::invalid(
                "mesh.phase",
                self.meshes[i].name.as_str(),
                "the meshes' phase references form a loop: give one of them a phase",
            ));
        }
        for m in meshes.iter_mut() {
            m.phase_angle = m.phase * m.pair.period;
        }
        Ok(())
    }
}
