//! Greedy routing in the covering space of a circle domain made by reflections through its
//! boundary circles (Sarkar, Zeng, Gao, Gu, IPSN 2010): the domain `D` and its images under the
//! words `sigma_{w_1} ... sigma_{w_k}` in the inversions `sigma_i` through the circles (reduced:
//! no letter twice in a row), glued along the images of the circles. A study reflects through
//! the hole circles and the outer one: the copy through a hole is bounded by the image of the
//! outer circle too, and without its reflection that boundary does not continue, so routes in
//! the copy crowd along it (on a field with a central lake the most loaded nodes were then the
//! outer edge's). A packet heads for the image
//! of its target nearest to its source; at a node on hole `i` it may step into the neighbouring
//! copy (the word with `i` appended, or removed if it ends with `i`), which continues the
//! domain through the hole. Routes that would hug a hole's boundary are spread over both sides.
//!
//! Every copy is a circle domain (inversions map circles to circles), so greedy forwarding has
//! no local minimum but the target in the glued domain either.

use crate::embed::Circle;
use crate::links::SurfaceLinks;
use crate::radio::Graph;
use crate::routing::{distance, Packet, Route};

/// A reduced word in the hole reflections: `word[0]` applied last.
type Word = Vec<u16>;

/// The covering space of a circle domain up to a number of reflections.
#[derive(Clone, Debug)]
pub struct Covering {
    circles: Vec<Circle>,
    /// The hole each node lies on (index into `circles`), or `u16::MAX`.
    hole_of: Vec<u16>,
    levels: usize,
    words: Vec<Word>,
    /// The surface's edges that are not radio links, crossed by their relay paths.
    links: SurfaceLinks,
}

impl Covering {
    /// The covering of the circle domain with reflecting circles `circles` (its holes' and,
    /// when it is to continue through it, its outer one), `hole_of[v]` the circle node `v` is
    /// on (`u16::MAX` for none), with copies up to `levels` reflections deep.
    pub fn new(circles: Vec<Circle>, hole_of: Vec<u16>, levels: usize) -> Self {
        let h = circles.len() as u16;
        let mut words: Vec<Word> = vec![Vec::new()];
        let mut frontier: Vec<Word> = vec![Vec::new()];
        for _ in 0..levels {
            let mut next = Vec::new();
            for w in &frontier {
                for i in 0..h {
                    if w.last() != Some(&i) {
                        let mut x = w.clone();
                        x.push(i);
                        next.push(x);
                    }
                }
            }
            words.extend(next.iter().cloned());
            frontier = next;
        }
        Self {
            circles,
            hole_of,
            levels,
            words,
            links: SurfaceLinks::default(),
        }
    }

    /// This covering with the linked surface neighbours of `links` as candidates too, as
    /// [`crate::GreedyRouter::with_links`].
    pub fn with_links(mut self, links: SurfaceLinks) -> Self {
        self.links = links;
        self
    }

    /// Number of copies (words of at most `levels` letters).
    pub fn copies(&self) -> usize {
        self.words.len()
    }

    /// The image of `z` in the copy `word`.
    fn image(&self, word: &[u16], z: [f64; 2]) -> [f64; 2] {
        word.iter()
            .rev()
            .fold(z, |p, &i| self.circles[i as usize].invert(p))
    }

    /// Greedy routing of `packet` on `graph` in the covering over the virtual coordinates
    /// `coords` (#N; nodes with `usable[v]` false are never used): to the image of the target
    /// nearest to the source's position, a step into a neighbouring copy allowed at nodes on a
    /// hole; linked surface neighbours ([`Covering::with_links`]) are reached through their
    /// relays. Delivered on reaching the target node in any copy; stuck when no neighbour in the
    /// current or the neighbouring copy is strictly closer to the chosen image.
    pub fn route(
        &self,
        graph: &Graph,
        coords: &[[f64; 2]],
        usable: &[bool],
        packet: Packet,
    ) -> Route {
        self.walk(graph, coords, usable, packet, None)
    }

    /// [`Covering::route`], and the position in the covering of every node the packet visits
    /// (relays included): its image in the copy the packet is in there, as it is to be drawn
    /// (a route that goes through a hole runs inside the hole's circle).
    pub fn route_in_copies(
        &self,
        graph: &Graph,
        coords: &[[f64; 2]],
        usable: &[bool],
        packet: Packet,
    ) -> (Route, Vec<[f64; 2]>) {
        let mut points = Vec::new();
        let route = self.walk(graph, coords, usable, packet, Some(&mut points));
        (route, points)
    }

    /// The walk of [`Covering::route`]; with `points`, the covering positions of the visited
    /// nodes are pushed onto it.
    fn walk(
        &self,
        graph: &Graph,
        coords: &[[f64; 2]],
        usable: &[bool],
        packet: Packet,
        mut points: Option<&mut Vec<[f64; 2]>>,
    ) -> Route {
        let (s, t) = (packet.source as usize, packet.target as usize);
        let start = coords[s];
        let mut goal = coords[t];
        let mut best = distance(start, goal);
        for w in self.words.iter().skip(1) {
            let g = self.image(w, coords[t]);
            let d = distance(start, g);
            if d < best {
                best = d;
                goal = g;
            }
        }
        let mut v = s;
        let mut word: Word = Vec::new();
        let mut here = best;
        let mut path = vec![packet.source];
        if let Some(points) = points.as_mut() {
            points.push(start);
        }
        while v != t {
            let hole = self.hole_of[v];
            let mut other: Option<Word> = None;
            if hole != u16::MAX {
                let mut w = word.clone();
                if w.last() == Some(&hole) {
                    w.pop();
                } else if w.len() < self.levels {
                    w.push(hole);
                } else {
                    w.clear();
                    w.push(u16::MAX);
                }
                if w.first() != Some(&u16::MAX) {
                    other = Some(w);
                }
            }
            let mut choice: Option<(f64, usize, bool, &[u32])> = None;
            let direct = graph.neighbors(v).iter().map(|&y| (y, &[][..]));
            for (y, relays) in direct.chain(self.links.of(v)) {
                let y = y as usize;
                if !usable[y] {
                    continue;
                }
                let d = distance(self.image(&word, coords[y]), goal);
                if d < here && choice.is_none_or(|c| d < c.0) {
                    choice = Some((d, y, false, relays));
                }
                if let Some(w) = &other {
                    let d = distance(self.image(w, coords[y]), goal);
                    if d < here && choice.is_none_or(|c| d < c.0) {
                        choice = Some((d, y, true, relays));
                    }
                }
            }
            let Some((d, y, switch, relays)) = choice else {
                return Route {
                    delivered: false,
                    path,
                };
            };
            if switch {
                if let Some(w) = other {
                    word = w;
                }
            }
            path.extend_from_slice(relays);
            here = d;
            v = y;
            path.push(y as u32);
            if let Some(points) = points.as_mut() {
                points.extend(
                    relays
                        .iter()
                        .chain([&path[path.len() - 1]])
                        .map(|&r| self.image(&word, coords[r as usize])),
                );
            }
        }
        Route {
            delivered: true,
            path,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_are_reduced_and_counted() {
        let c = Circle {
            center: [0.0, 0.0],
            radius: 0.2,
        };
        let cov = Covering::new(vec![c, c, c], vec![], 2);
        // 1 + 3 + 3 * 2 reduced words.
        assert_eq!(cov.copies(), 10);
        // An inversion fixes its circle and is an involution.
        let z = [0.2 * 0.6, 0.2 * 0.8];
        let w = cov.image(&[0], z);
        assert!(distance(w, z) < 1e-15);
        let q = [0.5, 0.1];
        assert!(distance(cov.image(&[0, 0], q), q) < 1e-15);
    }
}
