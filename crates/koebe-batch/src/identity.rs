//! A job's identity and the shards of a manifest.
//!
//! A job is known by a 64-bit hash of its manifest entry written canonically (object keys sorted,
//! no spaces), so the same entry has the same identity wherever it stands in the manifest, on any
//! machine and in any run. Shards and resume markers are keyed by it: reordering a manifest keeps
//! every job in its shard, and changing a job's options makes it a new job.

use crate::BatchError;
use serde_json::Value;
use std::fmt;
use std::str::FromStr;

/// The identity of a job: the 64-bit FNV-1a hash (Fowler, Noll, Vo) of its entry's canonical JSON.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct JobId(pub u64);

impl JobId {
    /// The identity of a manifest entry (any JSON value): the hash of its canonical text, in which
    /// object keys are sorted and no white space separates tokens.
    pub fn of_value(value: &Value) -> Self {
        let mut hash = Fnv1a::new();
        write_canonical(value, &mut hash);
        JobId(hash.0)
    }

    /// The identity of a manifest line that is not a JSON object: the hash of its text with
    /// surrounding white space removed.
    pub fn of_text(text: &str) -> Self {
        let mut hash = Fnv1a::new();
        hash.write(text.trim().as_bytes());
        JobId(hash.0)
    }
}

impl fmt::Display for JobId {
    /// Sixteen lower-case hexadecimal digits.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:016x}", self.0)
    }
}

/// The 64-bit FNV-1a hash: xor a byte, multiply by the FNV prime.
struct Fnv1a(u64);

impl Fnv1a {
    const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;

    fn new() -> Self {
        Fnv1a(Self::OFFSET)
    }

    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(Self::PRIME);
        }
    }
}

/// Feeds the canonical text of `value` into `hash`: JSON with object keys in sorted order (whatever
/// order the map keeps them in) and no white space.
fn write_canonical(value: &Value, hash: &mut Fnv1a) {
    match value {
        Value::Null | Value::Bool(_) | Value::Number(_) | Value::String(_) => {
            hash.write(value.to_string().as_bytes());
        }
        Value::Array(items) => {
            hash.write(b"[");
            for (k, item) in items.iter().enumerate() {
                if k > 0 {
                    hash.write(b",");
                }
                write_canonical(item, hash);
            }
            hash.write(b"]");
        }
        Value::Object(map) => {
            let mut keys: Vec<&String> = map.keys().collect();
            keys.sort();
            hash.write(b"{");
            for (k, key) in keys.into_iter().enumerate() {
                if k > 0 {
                    hash.write(b",");
                }
                hash.write(Value::String(key.clone()).to_string().as_bytes());
                hash.write(b":");
                write_canonical(&map[key], hash);
            }
            hash.write(b"}");
        }
    }
}

/// The `index`-th of `count` disjoint slices of a manifest (`--shard I/N`), chosen by job identity.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub struct Shard {
    /// Which slice, `0 <= index < count`.
    pub index: u32,
    /// How many slices the manifest is cut into, at least 1.
    pub count: u32,
}

impl Shard {
    /// Whether the job `id` belongs to this shard: its identity, mixed by the SplitMix64 finalizer
    /// (Steele, Lea, Flood 2014) so that every bit of the hash counts, modulo `count`.
    pub fn contains(&self, id: JobId) -> bool {
        let mut z = id.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        z % u64::from(self.count) == u64::from(self.index)
    }

    /// The shard's name in file names: `I-of-N`.
    pub fn tag(&self) -> String {
        format!("{}-of-{}", self.index, self.count)
    }
}

impl fmt::Display for Shard {
    /// `I/N`, as on the command line.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = BatchError;

    /// Parses `I/N` with `0 <= I < N`.
    fn from_str(text: &str) -> Result<Self, BatchError> {
        let bad = |why: &str| BatchError::Shard {
            text: text.to_string(),
            why: why.to_string(),
        };
        let (i, n) = text
            .split_once('/')
            .ok_or_else(|| bad("expected I/N, for example 0/4"))?;
        let index: u32 = i
            .trim()
            .parse()
            .map_err(|_| bad("I is not a whole number"))?;
        let count: u32 = n
            .trim()
            .parse()
            .map_err(|_| bad("N is not a whole number"))?;
        if count == 0 {
            return Err(bad("N must be at least 1"));
        }
        if index >= count {
            return Err(bad("I must be less than N (shards count from 0)"));
        }
        Ok(Shard { index, count })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn identity_ignores_key_order_and_spacing() {
        let a: Value =
            serde_json::from_str(r#"{"command":"disk","input":"a.obj","options":{"x":1,"y":2}}"#)
                .unwrap();
        let b: Value = serde_json::from_str(
            r#"{ "options": {"y": 2, "x": 1}, "input": "a.obj", "command": "disk" }"#,
        )
        .unwrap();
        assert_eq!(JobId::of_value(&a), JobId::of_value(&b));
        let c = json!({"command": "disk", "input": "a.obj", "options": {"x": 1, "y": 3}});
        assert_ne!(JobId::of_value(&a), JobId::of_value(&c));
    }

    #[test]
    fn fnv1a_matches_published_values() {
        // Test vectors of the FNV reference: "" and "a".
        assert_eq!(JobId::of_text("").0, 0xcbf2_9ce4_8422_2325);
        assert_eq!(JobId::of_text("a").0, 0xaf63_dc4c_8601_ec8c);
        assert_eq!(JobId(0xab).to_string(), "00000000000000ab");
    }

    #[test]
    fn shards_partition_the_identities() {
        let shards: Vec<Shard> = (0..3).map(|i| Shard { index: i, count: 3 }).collect();
        let mut sizes = [0usize; 3];
        for k in 0..3000u64 {
            let id = JobId::of_value(&json!({ "input": format!("mesh{k}.obj") }));
            let owners: Vec<usize> = (0..3).filter(|&s| shards[s].contains(id)).collect();
            assert_eq!(owners.len(), 1, "job {k} belongs to {owners:?}");
            sizes[owners[0]] += 1;
        }
        // Each shard gets about a third; a binomial deviation of 8 standard deviations is 200.
        for size in sizes {
            assert!((800..1200).contains(&size), "{sizes:?}");
        }
    }

    #[test]
    fn shard_parsing() {
        assert_eq!(
            "2/3".parse::<Shard>().unwrap(),
            Shard { index: 2, count: 3 }
        );
        for bad in ["3/3", "1", "a/3", "0/0", "-1/3"] {
            let err = bad.parse::<Shard>().unwrap_err().to_string();
            assert!(err.contains(bad), "{err}");
        }
    }
}
