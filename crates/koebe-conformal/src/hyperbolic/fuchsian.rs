//! The Fuchsian group of a uniformized closed surface: side pairings of the fundamental polygon
//! as SU(1, 1) matrices, the `2 g` generators and their defining relation (DESIGN section 4).
//!
//! Pairing of a cut halfedge `h` (tail `p`, head `q`, in face `f`) with twin `g` (in face `f'`):
//! the isometry `T_h` that carries the layout of `g`'s endpoints onto `p` and `q`. It moves the
//! laid-out face `f'` next to `f` across `h`: a deck transformation of the universal cover.
//! Every cut edge on one polygon side has the same pairing, so it is computed once per side,
//! from the holonomy of the metric (the `holonomy` module), not from the laid-out points.
//!
//! Generators: the cut graph of a closed surface is the pruned primal tree of the tree-cotree
//! decomposition plus `2 g` edges that are in neither the tree nor the dual tree. Removing a
//! neighbourhood of the primal tree (a disk) leaves a surface that retracts onto the dual graph
//! of the non-tree edges, whose fundamental group is free on the `2 g` loops that cross one of
//! those edges once and otherwise stay in the dual tree. So the pairings `G_k` of the `2 g`
//! non-tree cut edges generate the group, and the boundary of the tree's neighbourhood gives the
//! one relation: walking around the tree (along tree edges, turning around each vertex) crosses
//! each non-tree cut edge twice, once each way, and the product of the pairings crossed, in
//! order, is `+-I` because the loop is contractible. This relation is the vertex cycle of the
//! `4 g`-gon obtained by contracting the tree to a point (Poincare's polygon theorem); it is a
//! product of `g` commutators exactly when that polygon is canonical.

use super::mobius::DiskMobius;
use super::polygon::PolygonSide;
use crate::error::ConformalError;
use koebe_discrete::homology::{CutMesh, EdgeRole};
use koebe_discrete::mobius::{extended_product, ExtendedMobius};
use koebe_mesh::connectivity::{Halfedge, HalfedgeMesh};
use serde::Serialize;

/// A letter of a word in the generators: generator `generator`, or its inverse.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Letter {
    /// Index of the generator.
    pub generator: u32,
    /// Whether the letter is the inverse of the generator.
    pub inverse: bool,
}

/// A Fuchsian generator: the pairing of the two sides of one non-tree cut edge.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FuchsianGenerator {
    /// The isometry; it carries the side of the edge's second halfedge onto the side of its
    /// first halfedge.
    pub mobius: DiskMobius,
    /// The cut edge (numbering of the input's `HalfedgeMesh`) it pairs.
    pub edge: u32,
}

/// Per halfedge, the pairing of the polygon side it lies on (`None` off the cut).
pub(crate) fn halfedge_pairings<T: Copy>(
    halfedge_count: usize,
    sides: &[PolygonSide],
    pairings: &[T],
) -> Vec<Option<T>> {
    let mut out = vec![None; halfedge_count];
    for (side, t) in sides.iter().zip(pairings) {
        for &h in &side.halfedges {
            out[h as usize] = Some(*t);
        }
    }
    out
}

/// The `2 g` generators: the pairings of the cut edges that are not primal tree edges.
pub(crate) fn generators(
    cut: &CutMesh,
    he: &HalfedgeMesh,
    roles: &[EdgeRole],
    pairings: &[Option<DiskMobius>],
) -> Vec<FuchsianGenerator> {
    let eh = he.edge_halfedge_array();
    (0..he.edge_count())
        .filter(|&e| cut.is_cut_edge[e] && roles[e] != EdgeRole::Tree)
        .filter_map(|e| {
            pairings[eh[e][0] as usize].map(|mobius| FuchsianGenerator {
                mobius,
                edge: e as u32,
            })
        })
        .collect()
}

/// The letter of every halfedge: generator `k`'s letter on halfedge `h0` of its edge, the inverse
/// on the twin, `None` off the generators' edges.
fn halfedge_letters(he: &HalfedgeMesh, generators: &[FuchsianGenerator]) -> Vec<Option<Letter>> {
    let eh = he.edge_halfedge_array();
    let mut letter_of = vec![None; he.halfedge_count()];
    for (k, g) in generators.iter().enumerate() {
        let [h0, h1] = eh[g.edge as usize];
        letter_of[h0 as usize] = Some(Letter {
            generator: k as u32,
            inverse: false,
        });
        letter_of[h1 as usize] = Some(Letter {
            generator: k as u32,
            inverse: true,
        });
    }
    letter_of
}

/// The relation word: the generators crossed by the walk around the primal tree (module
/// documentation), with the product of their pairings in that order.
pub(crate) fn tree_relation(
    he: &HalfedgeMesh,
    roles: &[EdgeRole],
    generators: &[FuchsianGenerator],
) -> Result<(Vec<Letter>, DiskMobius), ConformalError> {
    let eh = he.edge_halfedge_array();
    let letter_of = halfedge_letters(he, generators);
    let is_tree = |h: Halfedge| roles[he.edge(h).index()] == EdgeRole::Tree;
    let Some(start) = (0..he.edge_count())
        .find(|&e| roles[e] == EdgeRole::Tree)
        .map(|e| Halfedge(eh[e][0]))
    else {
        return Err(ConformalError::InvalidArgument(
            "the primal tree of the homology basis has no edge".into(),
        ));
    };
    let mut word = Vec::new();
    let mut h = start;
    // Each halfedge is passed at most once per tour.
    for _ in 0..=he.halfedge_count() {
        let mut c = h.next();
        let mut turns = 0;
        while !is_tree(c) {
            if let Some(letter) = letter_of[c.index()] {
                word.push(letter);
            }
            let Some(t) = he.twin(c) else {
                return Err(ConformalError::InvalidArgument(format!(
                    "halfedge {} has no twin on a closed surface",
                    c.0
                )));
            };
            c = t.next();
            turns += 1;
            if turns > he.halfedge_count() {
                break;
            }
        }
        h = c;
        if h == start {
            let matrices: Vec<DiskMobius> = generators.iter().map(|g| g.mobius).collect();
            let product = word_product(&word, &matrices);
            return Ok((word, product));
        }
    }
    Err(ConformalError::InvalidArgument(
        "the walk around the primal tree did not close".into(),
    ))
}

/// The largest distance to `+-I` of the product of the pairings crossed around a vertex, over
/// the vertices on the cut graph (Poincare's vertex cycles of the full polygon).
pub(crate) fn vertex_cycle_error(
    cut: &CutMesh,
    he: &HalfedgeMesh,
    pairings: &[Option<DiskMobius>],
) -> f64 {
    let mut on_cut = vec![false; he.vertex_count()];
    for (e, &[a, b]) in he.edge_vertices().iter().enumerate() {
        if cut.is_cut_edge[e] {
            on_cut[a as usize] = true;
            on_cut[b as usize] = true;
        }
    }
    let mut worst: f64 = 0.0;
    for v in (0..he.vertex_count()).filter(|&v| on_cut[v]) {
        // Counter-clockwise from face(h) to the next face across prev(h).
        let product = extended_product(he.outgoing(v).filter_map(|h| pairings[h.prev().index()]));
        worst = worst.max(product.distance_to_identity());
    }
    worst
}

/// The sides of the `4 g`-gon obtained by contracting the primal tree: the non-tree cut
/// halfedges in the order of the cut mesh's boundary walk; halfedge `h0` of generator `k`'s edge
/// gives letter `k`, its twin the inverse.
pub(crate) fn boundary_word(
    he: &HalfedgeMesh,
    generators: &[FuchsianGenerator],
    boundary: impl Iterator<Item = u32>,
) -> Vec<Letter> {
    let letter_of = halfedge_letters(he, generators);
    boundary.filter_map(|h| letter_of[h as usize]).collect()
}

/// Whether the cyclic `word` is, after some rotation, `x1 y1 x1^-1 y1^-1 x2 y2 ...` with each
/// generator once (a product of commutators).
pub fn is_product_of_commutators(word: &[Letter]) -> bool {
    let n = word.len();
    if n == 0 || n % 4 != 0 {
        return false;
    }
    (0..n).any(|r| {
        let w = |k: usize| word[(r + k) % n];
        (0..n / 4).all(|j| {
            let (x, y, xi, yi) = (w(4 * j), w(4 * j + 1), w(4 * j + 2), w(4 * j + 3));
            x.generator == xi.generator
                && y.generator == yi.generator
                && x.generator != y.generator
                && x.inverse != xi.inverse
                && y.inverse != yi.inverse
        })
    })
}

/// A generator of a canonical basis of the Fuchsian group: its matrix and its word in the side
/// generators.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CanonicalGenerator {
    /// The isometry: the product, in order, of the side generators' matrices (or inverses)
    /// along `word` (in [`HyperbolicMap`](super::HyperbolicMap), then moved onto the canonical
    /// relation by a relative change of about the rounding).
    pub mobius: DiskMobius,
    /// The word in the side generators (indices into `HyperbolicMap::side_generators`), freely
    /// reduced.
    pub word: Vec<Letter>,
}

/// The canonical surface word `a1 b1 a1^-1 b1^-1 ... ag bg ag^-1 bg^-1` in the generators
/// `a_k = 2 k`, `b_k = 2 k + 1`.
pub(crate) fn canonical_word(genus: usize) -> Vec<Letter> {
    let letter = |generator: usize, inverse: bool| Letter {
        generator: generator as u32,
        inverse,
    };
    (0..genus)
        .flat_map(|k| {
            [
                letter(2 * k, false),
                letter(2 * k + 1, false),
                letter(2 * k, true),
                letter(2 * k + 1, true),
            ]
        })
        .collect()
}

/// `[A_1, B_1] ... [A_g, B_g]` with `[A, B] = A B A^-1 B^-1`, for `generators` in the order
/// `A_1, B_1, ..., A_g, B_g` (an odd last one is ignored): `+-I` for a canonical basis.
/// Evaluated in extended precision ([`extended_product`]), so that its distance to `+-I`
/// measures the generators, not the rounding of `4 g` products of large matrices.
pub fn commutator_product(generators: &[DiskMobius]) -> DiskMobius {
    extended_product(
        generators
            .chunks_exact(2)
            .flat_map(|pair| [pair[0], pair[1], pair[0].inverse(), pair[1].inverse()]),
    )
}

/// The product, in order, of `matrices[k]` (or its inverse) along `word`, in extended precision.
pub(crate) fn word_product(word: &[Letter], matrices: &[DiskMobius]) -> DiskMobius {
    let lifted: Vec<ExtendedMobius> = matrices.iter().map(|&g| g.into()).collect();
    extended_word_product(word, &lifted).round()
}

/// [`word_product`] of double-double matrices, without rounding.
pub(crate) fn extended_word_product(
    word: &[Letter],
    matrices: &[ExtendedMobius],
) -> ExtendedMobius {
    word.iter().fold(ExtendedMobius::IDENTITY, |m, l| {
        let g = matrices[l.generator as usize];
        m.compose(&if l.inverse { g.inverse() } else { g })
    })
}

/// A canonical basis of the group presented by one relator: the relator `relation` (a cyclic
/// word in the generators `0..n`, each generator once as itself and once inverted, as the
/// relation of a one-vertex polygon of a closed orientable surface is) brought to the normal
/// form `a1 b1 a1^-1 b1^-1 ... ag bg ag^-1 bg^-1` by the classical cut-and-paste steps
/// (Massey, "Algebraic Topology: An Introduction", chapter 1, section 8; Stillwell,
/// "Classical Topology and Combinatorial Group Theory", section 1.3), with `matrices[k]` the
/// matrix of generator `k`. Returns the `n` generators of the normal form, in the order
/// `a_1, b_1, ..., a_g, b_g`: words in the old generators and the products of their matrices.
///
/// The word is kept as `N K`, `K` the finished commutators. One step picks a letter `x` of `N`
/// and a letter `y` linked with it (occurring once between the two `x`, once after): read from
/// `x`, the relator is `x A y B x^-1 C y^-1 D`, with `K` inside one of `A`, `B`, `C`, `D`.
/// With the new generators `y' = A y B` and `x' = B^-1 C^-1 x` (substitutions triangular in
/// `x`, `y`, so the generators stay a free basis),
/// `x' y' x'^-1 y'^-1 A D C B = (C B)^-1 (x A y B x^-1 C y^-1 D) (C B)`, a conjugate of the
/// relator. Then `K` is moved next to the new commutator past the letters `T` on one side of it
/// by `T [a, b] = [T a T^-1, T b T^-1] T`, which leaves `N'`, four letters shorter, in front of
/// the finished part. Every sequence of such steps ends in a canonical basis; they differ in
/// the size of the matrices, so a beam search keeps the states whose generators move the origin
/// least (sum of `log |a|`), and of the finished bases the one whose product of commutators is
/// closest to the identity, or whose relation's partial products amplify one unit of rounding
/// least (squared size times the machine epsilon), whichever is larger, is returned. Every step is checked: the new relator, with each generator
/// replaced by its word, freely reduces to a cyclic conjugate of `relation`.
///
/// Fails with [`ConformalError::InvalidArgument`] if `relation` does not use each of the
/// `matrices.len()` generators exactly once each way, if a letter of `N` is linked with no
/// other (the word is not that of a one-vertex polygon of an orientable surface), or if a
/// check fails.
pub fn canonical_basis(
    relation: &[Letter],
    matrices: &[DiskMobius],
) -> Result<Vec<CanonicalGenerator>, ConformalError> {
    let lifted: Vec<ExtendedMobius> = matrices.iter().map(|&g| g.into()).collect();
    extended_canonical_basis(relation, &lifted)
}

/// [`canonical_basis`] of double-double generators: the search runs on their rounding, the
/// returned generators' matrices are their words' products in double-double, rounded once.
pub(crate) fn extended_canonical_basis(
    relation: &[Letter],
    extended: &[ExtendedMobius],
) -> Result<Vec<CanonicalGenerator>, ConformalError> {
    let matrices: Vec<DiskMobius> = extended.iter().map(ExtendedMobius::round).collect();
    let matrices = &matrices[..];
    let n = matrices.len();
    let invalid =
        |what: String| ConformalError::InvalidArgument(format!("canonical basis: {what}"));
    let mut count = vec![[0usize; 2]; n];
    for l in relation {
        let Some(c) = count.get_mut(l.generator as usize) else {
            return Err(invalid(format!(
                "letter of generator {} with {n} generators",
                l.generator
            )));
        };
        c[usize::from(l.inverse)] += 1;
    }
    if let Some(k) = count.iter().position(|c| *c != [1, 1]) {
        return Err(invalid(format!(
            "generator {k} occurs {} times and its inverse {} times; a surface relator has each once",
            count[k][0], count[k][1]
        )));
    }
    let state = State {
        words: (0..n as u32)
            .map(|generator| {
                vec![Letter {
                    generator,
                    inverse: false,
                }]
            })
            .collect(),
        mats: matrices.to_vec(),
        rest: relation.to_vec(),
        done: Vec::new(),
    };
    // Beam search over the admissible steps (starting letter, linked partner, side to move the
    // finished part to): every sequence of steps gives a canonical basis, and they differ in
    // how far their generators move the origin, which the rounding of their products follows.
    // Each step keeps the BEAM states whose generators move the origin least in total (sum of
    // log |a|); of the finished ones the basis whose product of commutators is closest to the
    // identity is returned.
    const BEAM: usize = 24;
    let mut beam = vec![state];
    while beam.iter().any(|s| !s.rest.is_empty()) {
        let mut next: Vec<(f64, State)> = Vec::new();
        for state in &beam {
            let found = state.successors();
            if found.is_empty() {
                return Err(invalid(format!(
                    "no two letters of {:?} are linked; not the word of a one-vertex polygon of \
                     an orientable surface",
                    state.rest
                )));
            }
            for s in found {
                let cost: f64 = s.mats.iter().map(|g| g.a[0].hypot(g.a[1]).ln()).sum();
                next.push((cost, s));
            }
        }
        next.sort_by(|a, b| a.0.total_cmp(&b.0));
        next.truncate(BEAM);
        beam = next.into_iter().map(|(_, s)| s).collect();
        for state in &beam {
            // The check: N' K' in the original generators is a cyclic conjugate of the relator.
            let expanded: Vec<Letter> = state
                .rest
                .iter()
                .chain(state.done.iter())
                .flat_map(|&l| letter_value(l, &state.words, &state.mats).0)
                .collect();
            if !cyclically_equal(&cyclic_reduce(free_reduce(expanded)), relation) {
                return Err(invalid(
                    "a cut-and-paste step did not give a conjugate of the relator".into(),
                ));
            }
        }
    }
    let basis = |state: &State| -> Vec<CanonicalGenerator> {
        // `done` is a product of commutators [x, y]: read the generators in that order.
        state
            .done
            .chunks_exact(4)
            .flat_map(|block| [block[0].generator, block[1].generator])
            .map(|g| {
                // The search's matrices were composed step by step; the returned one is the
                // word's product evaluated once in extended precision.
                let word = state.words[g as usize].clone();
                CanonicalGenerator {
                    mobius: extended_word_product(&word, extended).round(),
                    word,
                }
            })
            .collect()
    };
    // A basis whose relation passes through large partial products amplifies the rounding of
    // its generators by their squared size; the error to compare is the relation's distance
    // to the identity or that amplification of one unit of rounding, whichever is larger.
    let error = |b: &[CanonicalGenerator]| {
        let m: Vec<DiskMobius> = b.iter().map(|g| g.mobius).collect();
        let word = canonical_word(m.len() / 2);
        let mut prefix = ExtendedMobius::IDENTITY;
        let mut floor: f64 = 0.0;
        for l in &word {
            let g = ExtendedMobius::from(m[l.generator as usize]);
            prefix = prefix.compose(&if l.inverse { g.inverse() } else { g });
            floor = floor.max(prefix.size().powi(2) * f64::EPSILON);
        }
        commutator_product(&m).distance_to_identity().max(floor)
    };
    beam.iter()
        .map(basis)
        .min_by(|a, b| error(a).total_cmp(&error(b)))
        .ok_or_else(|| invalid("no canonical basis found".into()))
}

/// The normal form in progress: the current generators (words in the original ones and
/// matrices) and the relator `rest done`, `done` the finished commutators.
#[derive(Clone)]
struct State {
    words: Vec<Vec<Letter>>,
    mats: Vec<DiskMobius>,
    rest: Vec<Letter>,
    done: Vec<Letter>,
}

impl State {
    /// Every state one step of [`State::step`] away (none when `rest` is empty or no two of its
    /// letters are linked).
    fn successors(&self) -> Vec<State> {
        let m = self.rest.len();
        let mut out = Vec::new();
        for start in 0..m {
            let x = self.rest[start];
            let Some(q) = (1..m).find(|&k| self.rest[(start + k) % m] == inverse(x)) else {
                continue;
            };
            for p in 1..q {
                let y = self.rest[(start + p) % m];
                let Some(r) = (q + 1..m).find(|&k| self.rest[(start + k) % m] == inverse(y)) else {
                    continue;
                };
                for left in [true, false] {
                    out.push(self.step(start, [p, q, r], left));
                }
            }
        }
        out
    }

    /// The word and matrix of a word in the current generators.
    fn value(&self, w: &[Letter]) -> (Vec<Letter>, DiskMobius) {
        let mut word = Vec::new();
        let mut mat = DiskMobius::IDENTITY;
        for &l in w {
            let (lw, lm) = letter_value(l, &self.words, &self.mats);
            word.extend(lw);
            mat = mat.compose(&lm);
        }
        (free_reduce(word), mat)
    }

    /// One cut-and-paste step of [`canonical_basis`]: the relator read from `rest[start]` is
    /// `x A y B x^-1 C y^-1 D` with `y`, `x^-1`, `y^-1` at offsets `p < q < r`, the finished
    /// part `K` lying between the end of `rest` and its start (inside one of `A`, `B`, `C`,
    /// `D`). New generators `x' = B^-1 C^-1 x`, `y' = A y B`; the relator becomes
    /// `[x', y'] A D C B`, with `K` in it moved next to `[x', y']` past the letters `T` on its
    /// left (`T K = K^T T`, generators of `K` conjugated `g -> T g T^-1`) or on its right
    /// (`K T = T K^{T^-1}`).
    fn step(&self, start: usize, [p, q, r]: [usize; 3], left: bool) -> State {
        let m = self.rest.len();
        // Offset of the finished part in the rotated relator: before the letter at offset
        // `m - start` (the old first letter), `None` if nothing is finished yet.
        let k_at = (!self.done.is_empty()).then_some((m - start) % m);
        // Tokens: Some(letter) or None for the finished part.
        let segment = |from: usize, to: usize| -> Vec<Option<Letter>> {
            let mut out = Vec::new();
            for o in from..to {
                if k_at == Some(o) && o != 0 {
                    out.push(None);
                }
                out.push(Some(self.rest[(start + o) % m]));
            }
            out
        };
        // A finished part just before x, y, x^-1 or y^-1 ends the segment before that letter.
        let closed = |mut seg: Vec<Option<Letter>>, end: usize| {
            if k_at == Some(end % m) {
                seg.push(None);
            }
            seg
        };
        let a = closed(segment(1, p), p);
        let b = closed(segment(p + 1, q), q);
        let c = closed(segment(q + 1, r), r);
        let d = closed(segment(r + 1, m), m);
        let letters = |t: &[Option<Letter>]| t.iter().flatten().copied().collect::<Vec<_>>();
        // With the finished part spelled out: the new generators are words in all the old ones.
        let spelled = |t: &[Option<Letter>]| -> Vec<Letter> {
            t.iter()
                .flat_map(|l| match l {
                    Some(l) => vec![*l],
                    None => self.done.clone(),
                })
                .collect()
        };
        let inv_word = |w: &[Letter]| w.iter().rev().map(|&l| inverse(l)).collect::<Vec<_>>();
        let (x, y) = (self.rest[start], self.rest[(start + p) % m]);
        let y_new: Vec<Letter> = spelled(&a)
            .into_iter()
            .chain([y])
            .chain(spelled(&b))
            .collect();
        let x_new: Vec<Letter> = inv_word(&spelled(&b))
            .into_iter()
            .chain(inv_word(&spelled(&c)))
            .chain([x])
            .collect();
        let mut next = self.clone();
        let (xw, xm) = self.value(&x_new);
        let (yw, ym) = self.value(&y_new);
        // A D C B, split at the finished part.
        let tail: Vec<Option<Letter>> = a.into_iter().chain(d).chain(c).chain(b).collect();
        let split = tail.iter().position(Option::is_none);
        let (before, after): (Vec<Letter>, Vec<Letter>) = match split {
            Some(s) => (letters(&tail[..s]), letters(&tail[s + 1..])),
            None => (letters(&tail), Vec::new()),
        };
        if split.is_some() {
            // Conjugate the finished generators by T (left) or T^-1 (right).
            let t = if left {
                before.clone()
            } else {
                inv_word(&after)
            };
            let (tw, tm) = self.value(&t);
            let mut finished: Vec<u32> = self.done.iter().map(|l| l.generator).collect();
            finished.sort_unstable();
            finished.dedup();
            for g in finished {
                let k = g as usize;
                let w: Vec<Letter> = tw
                    .iter()
                    .chain(self.words[k].iter())
                    .copied()
                    .chain(inv_word(&tw))
                    .collect();
                next.words[k] = free_reduce(w);
                next.mats[k] = tm.compose(&self.mats[k]).compose(&tm.inverse());
            }
        }
        let (xs, ys) = (x.generator as usize, y.generator as usize);
        next.words[xs] = xw;
        next.mats[xs] = xm;
        next.words[ys] = yw;
        next.mats[ys] = ym;
        let plain = |l: Letter| Letter {
            generator: l.generator,
            inverse: false,
        };
        let block = [plain(x), plain(y), inverse(plain(x)), inverse(plain(y))];
        // Left: [x', y'] K^T T R; right: [x', y'] L R K'. Either way rest = L R.
        next.done = if left {
            block.iter().chain(self.done.iter()).copied().collect()
        } else {
            self.done.iter().chain(block.iter()).copied().collect()
        };
        next.rest = before.into_iter().chain(after).collect();
        next
    }
}

fn inverse(l: Letter) -> Letter {
    Letter {
        generator: l.generator,
        inverse: !l.inverse,
    }
}

/// The word (in the original generators) and matrix of one letter of the current generators.
fn letter_value(
    l: Letter,
    words: &[Vec<Letter>],
    mats: &[DiskMobius],
) -> (Vec<Letter>, DiskMobius) {
    let k = l.generator as usize;
    if l.inverse {
        (
            words[k].iter().rev().map(|&x| inverse(x)).collect(),
            mats[k].inverse(),
        )
    } else {
        (words[k].clone(), mats[k])
    }
}

/// Cancels adjacent `x x^-1` pairs.
fn free_reduce(word: Vec<Letter>) -> Vec<Letter> {
    let mut out: Vec<Letter> = Vec::with_capacity(word.len());
    for l in word {
        if out.last() == Some(&inverse(l)) {
            out.pop();
        } else {
            out.push(l);
        }
    }
    out
}

/// Cancels `x ... x^-1` pairs across the ends of a freely reduced word (its cyclic reduction).
fn cyclic_reduce(mut word: Vec<Letter>) -> Vec<Letter> {
    let mut start = 0;
    while word.len() >= start + 2 && word[start] == inverse(word[word.len() - 1]) {
        word.pop();
        start += 1;
    }
    word.split_off(start)
}

/// Whether `a` is a rotation of `b`.
fn cyclically_equal(a: &[Letter], b: &[Letter]) -> bool {
    a.len() == b.len()
        && (a.is_empty()
            || (0..a.len()).any(|r| (0..a.len()).all(|k| a[(r + k) % a.len()] == b[k])))
}
