//! A network read from CSV text: node positions plus an edge list, or an edge list alone.
//!
//! Format: one record a line, fields separated by commas, `#` starts a comment, blank lines are
//! ignored, and a first line that names columns (`id,x,y`, `source,target`, ...) is a header.
//! A record of three fields `NAME,X,Y` defines a node at `(X, Y)`; a record of two fields `A,B`
//! is a link between the nodes named `A` and `B`. With node records, every link must name a
//! defined node; without them (an edge list alone), the nodes are the names the links use, in
//! order of first appearance, and have no positions.

use crate::error::RouteError;
use crate::radio::Graph;
use std::collections::HashMap;

/// Column names that mark a header line.
const HEADER_WORDS: [&str; 9] = [
    "id", "node", "name", "x", "y", "source", "target", "from", "to",
];

/// A network: node names, optional positions and the links.
#[derive(Clone, Debug, PartialEq)]
pub struct Network {
    /// Node names as written, #N, in file order (node records first appearance).
    pub names: Vec<String>,
    /// Node positions `[x, y]`, #N, when the file gives them.
    pub positions: Option<Vec<[f64; 2]>>,
    /// The links.
    pub graph: Graph,
}

impl Network {
    /// Parses the CSV text of the module documentation; `source_name` names it in errors.
    ///
    /// Fails with [`RouteError::Parse`] naming the line of a record with another number of
    /// fields, a non-finite coordinate or a node defined twice, and with
    /// [`RouteError::MissingNode`] for a link naming a node that the node records do not define.
    pub fn parse_csv(text: &str, source_name: &str) -> Result<Self, RouteError> {
        let parse_error = |line: usize, reason: String| RouteError::Parse {
            source_name: source_name.to_string(),
            line,
            reason,
        };
        let mut names: Vec<String> = Vec::new();
        let mut positions: Vec<[f64; 2]> = Vec::new();
        let mut index: HashMap<String, u32> = HashMap::new();
        let mut links: Vec<(usize, String, String)> = Vec::new();
        let mut first = true;
        for (k, raw) in text.lines().enumerate() {
            let line = raw.split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            let header = first
                && fields
                    .iter()
                    .any(|f| HEADER_WORDS.contains(&f.to_ascii_lowercase().as_str()));
            first = false;
            if header {
                continue;
            }
            match fields.as_slice() {
                [name, x, y] => {
                    let mut p = [0.0; 2];
                    for (c, s) in [x, y].iter().enumerate() {
                        p[c] =
                            s.parse::<f64>()
                                .ok()
                                .filter(|v| v.is_finite())
                                .ok_or_else(|| {
                                    parse_error(k + 1, format!("'{s}' is not a finite coordinate"))
                                })?;
                    }
                    if index.contains_key(*name) {
                        return Err(parse_error(
                            k + 1,
                            format!("node '{name}' is defined twice"),
                        ));
                    }
                    index.insert(name.to_string(), names.len() as u32);
                    names.push(name.to_string());
                    positions.push(p);
                }
                [a, b] => links.push((k + 1, a.to_string(), b.to_string())),
                _ => {
                    return Err(parse_error(
                        k + 1,
                        format!(
                            "expected 'NAME,X,Y' (a node) or 'A,B' (a link), found {} fields",
                            fields.len()
                        ),
                    ))
                }
            }
        }
        let with_positions = !names.is_empty();
        let defined = names.len();
        let mut edges = Vec::with_capacity(links.len());
        for (line, a, b) in links {
            let mut ends = [0u32; 2];
            for (c, name) in [a, b].into_iter().enumerate() {
                ends[c] = match index.get(&name) {
                    Some(&i) => i,
                    None if with_positions => {
                        return Err(RouteError::MissingNode {
                            source_name: source_name.to_string(),
                            line,
                            node: name,
                            nodes: defined,
                        })
                    }
                    None => {
                        let i = names.len() as u32;
                        index.insert(name.clone(), i);
                        names.push(name);
                        i
                    }
                };
            }
            edges.push(ends);
        }
        if names.is_empty() {
            return Err(parse_error(0, "no nodes and no links".into()));
        }
        let graph = Graph::from_edges(names.len(), &edges)?;
        Ok(Self {
            names,
            positions: with_positions.then_some(positions),
            graph,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_and_links() {
        let text = "id,x,y\nn0,0,0\nn1,1,0\nn2,0,1\n# links\nn0,n1\nn1,n2\nn2,n0\nn1,n0\n";
        let net = Network::parse_csv(text, "net.csv").unwrap();
        assert_eq!(net.names, vec!["n0", "n1", "n2"]);
        assert_eq!(net.positions.as_ref().unwrap()[2], [0.0, 1.0]);
        assert_eq!(net.graph.edges(), vec![[0, 1], [0, 2], [1, 2]]);
    }

    #[test]
    fn edges_only() {
        let net = Network::parse_csv("source,target\n7,9\n9,4\n", "e.csv").unwrap();
        assert_eq!(net.names, vec!["7", "9", "4"]);
        assert!(net.positions.is_none());
        assert_eq!(net.graph.edges(), vec![[0, 1], [1, 2]]);
    }

    #[test]
    fn missing_node_and_bad_records_are_named() {
        let e = Network::parse_csv("a,0,0\nb,1,0\na,b\na,c\n", "m.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains("m.csv, line 4") && e.contains("'c'"), "{e}");
        let e = Network::parse_csv("a,0,0\nb,1,z\n", "m.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 2") && e.contains("'z'"), "{e}");
        let e = Network::parse_csv("a,0,0,1\n", "m.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains("4 fields"), "{e}");
        let e = Network::parse_csv("a,0,0\na,1,1\n", "m.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains("defined twice"), "{e}");
    }
}
