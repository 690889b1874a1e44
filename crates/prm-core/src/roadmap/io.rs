//! The roadmap file format: a versioned, checksummed, little-endian binary file that holds a
//! roadmap with everything needed to use it again (build once, query many times).
//!
//! # Layout (format version 1)
//! All integers are little-endian and fixed-width; `f64` values are IEEE-754 bit patterns, so
//! a loaded roadmap is bit-for-bit the saved one.
//!
//! | bytes | field |
//! |---|---|
//! | 0..8 | magic `\x89PRMRM\r\n` |
//! | 8..12 | format version (`u32`, [`FORMAT_VERSION`]) |
//! | 12..16 | section count `s` (`u32`) |
//! | 16..24 | file length in bytes (`u64`): a shorter file is truncated |
//! | 24..40 | version of the prm-core that wrote it (UTF-8, NUL-padded) |
//! | 40..48 | flags (`u64`, 0) |
//! | 48..56 | header checksum: XXH64 of bytes 0..48 followed by the section table |
//! | 56..64 | reserved (0) |
//! | 64..64+32s | section table: per section `kind: u32`, `0: u32`, `offset: u64`, `len: u64`, `checksum: u64` (XXH64 of the section's bytes) |
//! | … | the sections, back to back, in table order |
//!
//! Sections (kind, content):
//! 1. summary (88 bytes): `dof`, `key_group`, `key_len`, edge checking (`u32` each), then
//!    node, edge and component counts, valid / invalid / unchecked edge counts, invalid node
//!    count, samples drawn and enhancement rounds (`u64` each) — what [`read_info`] reports;
//! 2. planner options: the [`RoadmapOptions`] in 49 bytes of fixed fields;
//! 3. scene: an opaque blob given by the caller (the CLI stores the scene's TOML text);
//! 4. metadata: another opaque blob (the CLI stores `key=value` lines, e.g. the resolution);
//! 5. nodes: `n * dof` `f64`;
//! 6. keys: `n * key_len` `f64` (empty for the configuration metrics);
//! 7. node states: `n` bytes ([`NodeState::to_byte`]);
//! 8. edge ends: `m` pairs of `u32`;
//! 9. edge weights: `m` `f64`;
//! 10. edge states: `m` bytes ([`EdgeState::to_byte`]);
//! 11. components: `n` `u32`, the component number of each node (0 = the one holding node
//!     0, numbered by first appearance); checked against the recomputed components;
//! 12. landmarks (optional): `count: u32`, encoding `u32`, node count `u64`, edge count
//!     `u64`, then the landmark distances of the query search
//!     ([`Landmarks`](super::Landmarks)), node-major: for encoding 1 (written since 0.1.1)
//!     the step `f64` and `n * count` quantised `u16` (encodings 2 and 3, the same with the
//!     query search the table's trial chose: 2 A* from the start, 3 from both ends), for
//!     encoding 0 (read only)
//!     `n * count` `f32`; a loaded roadmap uses them without
//!     recomputing, and recomputes them when they are missing or do not fit;
//! 13. settings (optional, 8 bytes): rejected-edge policy (`u32`, 0 discard, 1 keep,
//!     [`RejectedEdges`]), then 0 (`u32`); missing means discard;
//! 14. query index (optional, written when the roadmap has one or has declined one, see
//!     [`Roadmap::prepare_queries`]): `status: u32` (0 made, 1 declined as it does not
//!     contract, 2 declined as A* does less work, 3 declined without contracting as the
//!     roadmap has more than three dimensions; a reader that does not know a status ignores
//!     the section), 0 (`u32`), node count and edge count
//!     (`u64`); when made, then shortcuts, core nodes and arcs `a` (`u64` each), the
//!     contraction level of each node (`n` `u32`), the arc ranges (`n + 1` `u32`), the arcs'
//!     other ends (`a` `u32`), middle nodes (`a` `u32`, `u32::MAX` for an edge) and weights
//!     (`a` `f64`), by node id. A loaded roadmap uses it only after checking it against its
//!     edges (levels, upward arcs, edges and their weights, shortcuts and their halves,
//!     every usable edge represented); one that does not fit is ignored.
//!
//! Sections 12 and 14 are caches: when one is damaged (wrong checksum) or does not parse, the
//! roadmap loads without it, and the landmark table or the query index is made again when
//! needed.
//!
//! Readers ignore sections of unknown kinds, so later minor versions can add some (files
//! without sections 12 to 14, written before them, load as before).
//!
//! # Trust
//! Loading never panics and never trusts the file. [`Roadmap::load`] and [`read_info`] open
//! only a regular file (a pipe or a device is refused before it is read) and check its header
//! and section table (magic, version, checksum, the length they state against the file's
//! size) before they read the rest. The section checksums, and every count against the byte
//! length of its section, are checked before anything is allocated for it; the roadmap is then
//! rebuilt with [`Roadmap::from_parts`], which checks
//! ranges and values, and its components and state counts are compared with the summary.
//! Edge weights are recomputed from the keys and must be the stored ones (unless the file
//! says the roadmap has weights of its own), the landmark table must be consistent with the
//! edges (for every usable edge and landmark, `|d(L, u) - d(L, v)| <= w(u, v)` up to the
//! rounding of the stored values; a table that is not is left out like a damaged cache), and
//! [`check_bounds`] (which the CLI calls with the embedded scene's space) refuses usable
//! nodes outside the bounds.
//!
//! What loading detects is accidental damage and inconsistency: a flipped bit, a truncated or
//! grown file, sections that disagree with each other. It does not detect a file forged on
//! purpose with its checksums recomputed and its parts kept consistent: edges rewired between
//! other nodes (with their true lengths as weights), or a changed robot or obstacle in the
//! embedded scene, can only be found by collision checks. `prm query FILE --scene SCENE`
//! (revalidation, [`Roadmap::revalidate`]) checks the edges again against a scene.
//!
//! Writing goes to a temporary file in the same folder that is flushed, synced and renamed
//! over the target, so a crash leaves the old file or the new one.
//!
//! # Examples
//! ```
//! use prm_core::*;
//! let space = ConfigSpace::new(vec![[0.0, 10.0], [0.0, 10.0]], 0.05).unwrap();
//! let checker = |q: &[f64]| (q[0] - 5.0).hypot(q[1] - 5.0) > 2.0;
//! let local = StraightLine::new(&space, &checker);
//! let ctx = PlanningContext { space: &space, checker: &checker, local_planner: &local, workspace: None };
//! let roadmap = Roadmap::build(&ctx, &RoadmapOptions::default().with_samples(100), &Termination::none(), &mut no_progress).unwrap();
//! let bytes = roadmap.to_bytes(b"scene text", b"");
//! let loaded = Roadmap::from_bytes(&bytes).unwrap();
//! assert_eq!(loaded.roadmap.to_parts(), roadmap.to_parts());
//! assert_eq!(loaded.scene, b"scene text");
//! assert!(Roadmap::from_bytes(&bytes[..bytes.len() - 1]).is_err());
//! ```

use std::io::{Read, Seek, SeekFrom, Write};
use std::num::NonZeroUsize;
use std::path::Path;

use thiserror::Error;

use crate::error::RoadmapPartsError;
use crate::metric::Metric;
use crate::options::{ConnectStrategy, Connection, RoadmapOptions, SamplerKind};

use super::hierarchy::{QueryIndexDeclined, StoredHierarchy};
use super::{
    EdgeChecking, EdgeState, NodeState, RejectedEdges, Roadmap, RoadmapParts, StateCounts,
};

/// The first 8 bytes of every roadmap file.
pub const MAGIC: [u8; 8] = *b"\x89PRMRM\r\n";

/// The format version this crate writes; it reads this one and older ones.
pub const FORMAT_VERSION: u32 = 1;

/// Size of the fixed header in bytes.
pub const HEADER_LEN: usize = 64;

const ENTRY_LEN: usize = 32;
const SUMMARY_LEN: usize = 88;
const OPTIONS_LEN: usize = 49;
const LANDMARKS_HEAD: usize = 24;

/// Landmark section encodings: `f32` values (read only) and `u16` steps with an `f64` step;
/// the same `u16` steps with the query search the table's trial chose (A* from the start,
/// or from both ends; see `Roadmap::bidirectional_pays`), so that a loaded table needs no
/// trial.
const LANDMARKS_F32: u32 = 0;
const LANDMARKS_QUANTISED: u32 = 1;
const LANDMARKS_QUANTISED_FORWARD: u32 = 2;
const LANDMARKS_QUANTISED_BIDIRECTIONAL: u32 = 3;
const SETTINGS_LEN: usize = 8;
/// Settings flag: the edge weights are the roadmap's own, not the metric lengths of the
/// edges' ends (a roadmap made from parts with other weights).
const SETTINGS_OWN_WEIGHTS: u32 = 1;
const INDEX_HEAD: usize = 24;
const INDEX_SIZES: usize = 24;

/// Query index section statuses.
const INDEX_MADE: u32 = 0;
const INDEX_DOES_NOT_CONTRACT: u32 = 1;
const INDEX_NOT_FASTER: u32 = 2;
/// (A reader older than this status ignores the section, and decides again.)
const INDEX_TOO_MANY_DIMENSIONS: u32 = 3;

/// The section kinds of format version 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Summary = 1,
    Options = 2,
    Scene = 3,
    Meta = 4,
    Nodes = 5,
    Keys = 6,
    NodeStates = 7,
    EdgeEnds = 8,
    EdgeWeights = 9,
    EdgeStates = 10,
    Components = 11,
    Landmarks = 12,
    Settings = 13,
    QueryIndex = 14,
}

const KINDS: [Kind; 14] = [
    Kind::Summary,
    Kind::Options,
    Kind::Scene,
    Kind::Meta,
    Kind::Nodes,
    Kind::Keys,
    Kind::NodeStates,
    Kind::EdgeEnds,
    Kind::EdgeWeights,
    Kind::EdgeStates,
    Kind::Components,
    Kind::Landmarks,
    Kind::Settings,
    Kind::QueryIndex,
];

impl Kind {
    fn name(self) -> &'static str {
        match self {
            Kind::Summary => "summary",
            Kind::Options => "options",
            Kind::Scene => "scene",
            Kind::Meta => "metadata",
            Kind::Nodes => "nodes",
            Kind::Keys => "keys",
            Kind::NodeStates => "node states",
            Kind::EdgeEnds => "edge ends",
            Kind::EdgeWeights => "edge weights",
            Kind::EdgeStates => "edge states",
            Kind::Components => "components",
            Kind::Landmarks => "landmarks",
            Kind::Settings => "settings",
            Kind::QueryIndex => "query index",
        }
    }

    fn from_u32(v: u32) -> Option<Self> {
        KINDS.iter().copied().find(|k| *k as u32 == v)
    }
}

/// A roadmap file that cannot be loaded. Messages are one lowercase sentence; the caller adds
/// the file name.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum LoadRoadmapError {
    /// The file cannot be read.
    #[error("cannot read the file: {0}")]
    Io(#[from] std::io::Error),
    /// Something other than a regular file (a folder, a device, a pipe) is at the path: it
    /// is refused before anything is read from it (a pipe would block, a device such as
    /// `/dev/zero` would never end).
    #[error("it exists and is not a regular file")]
    NotAFile,
    /// The file is shorter than the header.
    #[error("the file has only {len} bytes, too few for a roadmap header of {HEADER_LEN}")]
    TooShort {
        /// Bytes in the file.
        len: u64,
    },
    /// The magic bytes are wrong.
    #[error("the file is not a prm roadmap (its first bytes are not the roadmap magic)")]
    NotARoadmap,
    /// The file was written by a newer prm.
    #[error(
        "the file has format version {found}, newer than the supported {supported}; it was written by prm {writer}, upgrade prm to read it"
    )]
    NewerVersion {
        /// Version in the file.
        found: u32,
        /// Newest version this crate reads.
        supported: u32,
        /// The prm version that wrote the file.
        writer: String,
    },
    /// The format version is 0, which no prm writes.
    #[error("the file has format version {found}, which no prm version writes")]
    UnknownVersion {
        /// Version in the file.
        found: u32,
    },
    /// The file is shorter than its header says.
    #[error("the file is truncated: its header says {expected} bytes but it has {found}")]
    Truncated {
        /// Length in the header.
        expected: u64,
        /// Length found.
        found: u64,
    },
    /// The file is longer than its header says.
    #[error("the file has {found} bytes but its header says {expected}: data follows the roadmap")]
    TrailingBytes {
        /// Length in the header.
        expected: u64,
        /// Length found.
        found: u64,
    },
    /// The header or section table does not match its checksum.
    #[error("the header checksum does not match: the file is corrupt")]
    HeaderChecksum,
    /// A section does not match its checksum.
    #[error("the checksum of the {section} section does not match: the file is corrupt")]
    SectionChecksum {
        /// The section's name.
        section: &'static str,
    },
    /// A required section is missing.
    #[error("the file has no {section} section")]
    MissingSection {
        /// The section's name.
        section: &'static str,
    },
    /// A section's length does not fit its counts.
    #[error("the {section} section has {len} bytes, but the counts in the summary need {expected}")]
    SectionSize {
        /// The section's name.
        section: &'static str,
        /// Bytes in the section.
        len: u64,
        /// Bytes the counts need (`u64::MAX` when they overflow).
        expected: u64,
    },
    /// Another structural problem, described.
    #[error("the file is corrupt: {0}")]
    Corrupt(String),
    /// An edge weight is not the metric length of the edge (the distance of its ends' keys),
    /// and the file does not say that the roadmap has weights of its own.
    #[error(
        "the file is corrupt: edge {edge} has weight {weight}, but its ends are {distance} apart under the roadmap's metric"
    )]
    EdgeWeight {
        /// The edge's index.
        edge: usize,
        /// Its weight in the file.
        weight: f64,
        /// The metric distance of its ends.
        distance: f64,
    },
    /// A node the file holds as usable (not invalid) lies outside the bounds of the
    /// roadmap's space (see [`check_bounds`]).
    #[error(
        "node {node} lies outside the bounds of the roadmap's space (coordinate {coordinate} is {value}), yet the file holds it as usable"
    )]
    NodeOutOfBounds {
        /// The node's id.
        node: usize,
        /// The first coordinate out of bounds.
        coordinate: usize,
        /// Its value.
        value: f64,
    },
    /// The data does not form a roadmap.
    #[error("the roadmap in the file is inconsistent: {0}")]
    Parts(#[from] RoadmapPartsError),
}

/// A roadmap file that cannot be written.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum SaveRoadmapError {
    /// Writing, syncing or renaming failed.
    #[error("cannot write the file: {0}")]
    Io(#[from] std::io::Error),
    /// The path has no file name.
    #[error("the path has no file name")]
    NoFileName,
    /// Something other than a regular file (a folder, a device, a pipe) is at the path:
    /// replacing it with a file is not what anyone means.
    #[error("it exists and is not a regular file")]
    NotAFile,
    /// The file exists and this user may not write it (a rename would replace it all the
    /// same, as its folder is writable, and give it to this user; `cp` refuses too).
    #[error("it is write-protected (this user may not write it), so it is not replaced")]
    WriteProtected,
    /// A file that is not a prm roadmap (its first bytes are not the [`MAGIC`]) is at the
    /// path: a roadmap does not replace it (a scene given as the output by mistake, say).
    #[error(
        "it exists and is not a prm roadmap (its first bytes are not the roadmap magic), so it is not replaced"
    )]
    NotARoadmap,
}

/// Checks that a roadmap file may be written at `path`: nothing is there, or an empty file,
/// or a regular file (or a link to one) whose first bytes are the roadmap [`MAGIC`]. Only its
/// first 8 bytes are read. [`Roadmap::save`] checks it too; a caller checks it before the work
/// so that a wrong output is refused before the roadmap is built.
///
/// # Errors
/// [`SaveRoadmapError::NotARoadmap`] for a file with other contents,
/// [`SaveRoadmapError::NotAFile`] for a folder, a device or a pipe, and
/// [`SaveRoadmapError::Io`] when the file cannot be read.
pub fn check_roadmap_target(path: &Path) -> Result<(), SaveRoadmapError> {
    let meta = match std::fs::metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(e.into()),
    };
    if !meta.is_file() {
        return Err(SaveRoadmapError::NotAFile);
    }
    if meta.len() == 0 {
        return Ok(()); // nothing in it to lose (`mktemp`, `touch`)
    }
    if !is_roadmap_file(path)? {
        return Err(SaveRoadmapError::NotARoadmap);
    }
    Ok(())
}

/// Whether `path` (a link followed) is a file whose first bytes are the roadmap [`MAGIC`]:
/// what [`check_roadmap_target`] requires of a file a roadmap replaces, and what other
/// outputs (a trajectory, a picture) refuse to replace. Only the first 8 bytes are read.
///
/// # Errors
/// An I/O error when the file exists but cannot be opened or read (`Ok(false)` when nothing
/// is there).
pub fn is_roadmap_file(path: &Path) -> std::io::Result<bool> {
    let file = match std::fs::File::open(path) {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(false),
        Err(e) => return Err(e),
    };
    if !file.metadata()?.is_file() {
        return Ok(false);
    }
    let mut head = Vec::with_capacity(MAGIC.len());
    file.take(MAGIC.len() as u64).read_to_end(&mut head)?;
    Ok(head == MAGIC)
}

/// What a roadmap file holds, as far as its header, table and small sections tell (see
/// [`read_info`]).
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct RoadmapInfo {
    /// Format version of the file.
    pub format_version: u32,
    /// Version of the prm-core that wrote it.
    pub prm_version: String,
    /// File size in bytes.
    pub file_len: u64,
    /// Coordinates per node.
    pub dof: usize,
    /// Values per key.
    pub key_len: usize,
    /// Planner options the roadmap was built with.
    pub options: RoadmapOptions,
    /// How new edges are checked.
    pub checking: EdgeChecking,
    /// Nodes.
    pub nodes: u64,
    /// Edges (all states).
    pub edges: u64,
    /// Connected components of the valid nodes (as
    /// [`Roadmap::component_count`](super::Roadmap::component_count)).
    pub components: u64,
    /// Edges by state.
    pub edge_states: StateCounts,
    /// Nodes in collision.
    pub invalid_nodes: u64,
    /// Samples drawn while building.
    pub samples_drawn: u64,
    /// Enhancement rounds done.
    pub enhance_rounds: u64,
    /// The scene blob.
    pub scene: Vec<u8>,
    /// The metadata blob.
    pub meta: Vec<u8>,
    /// The query index decision the file holds, if any (see [`SavedIndex`]).
    pub query_index: Option<SavedIndex>,
}

/// The query index decision a roadmap file holds. From [`read_info`], what the head of its
/// section says (for the file's node and edge counts; the hierarchy itself is checked only
/// when the roadmap is loaded, and ignored if it does not fit); from [`Roadmap::from_bytes`],
/// what the loaded roadmap kept.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum SavedIndex {
    /// A contraction hierarchy: its shortcuts and its size in the file.
    #[non_exhaustive]
    Made {
        /// Shortcuts added to the edges.
        shortcuts: u64,
        /// Bytes of the section.
        bytes: u64,
    },
    /// Declined, and why.
    Declined(QueryIndexDeclined),
}

/// A loaded roadmap file.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct LoadedRoadmap {
    /// The roadmap.
    pub roadmap: Roadmap,
    /// The scene blob saved with it.
    pub scene: Vec<u8>,
    /// The metadata blob saved with it.
    pub meta: Vec<u8>,
    /// Header and summary.
    pub info: RoadmapInfo,
    /// The caches the file holds that loading left out: damaged (a wrong checksum, or a
    /// section that does not parse) or not made for this roadmap. The roadmap is whole
    /// without them; the landmark table or the query index is made again when needed.
    pub ignored: Vec<IgnoredCache>,
}

/// A cache section of a roadmap file (sections 12 and 14, see the [module docs](self)) that
/// loading left out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum IgnoredCache {
    /// The landmark table: damaged, or made for another number of nodes or edges.
    Landmarks,
    /// The query index: damaged, or not sound for the roadmap's usable edges.
    QueryIndex,
}

impl std::fmt::Display for IgnoredCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Landmarks => "landmark table",
            Self::QueryIndex => "query index",
        })
    }
}

// ---------------------------------------------------------------------------------------------
// XXH64, written from the published specification (Yann Collet's xxHash, XXH64 algorithm).

const P1: u64 = 0x9E37_79B1_85EB_CA87;
const P2: u64 = 0xC2B2_AE3D_27D4_EB4F;
const P3: u64 = 0x1656_67B1_9E37_79F9;
const P4: u64 = 0x85EB_CA77_C2B2_AE63;
const P5: u64 = 0x27D4_EB2F_1656_67C5;

fn u64_at(b: &[u8], i: usize) -> u64 {
    let mut w = [0u8; 8];
    w.copy_from_slice(&b[i..i + 8]);
    u64::from_le_bytes(w)
}

fn u32_at(b: &[u8], i: usize) -> u32 {
    let mut w = [0u8; 4];
    w.copy_from_slice(&b[i..i + 4]);
    u32::from_le_bytes(w)
}

fn xx_round(acc: u64, input: u64) -> u64 {
    acc.wrapping_add(input.wrapping_mul(P2))
        .rotate_left(31)
        .wrapping_mul(P1)
}

fn xx_merge(acc: u64, v: u64) -> u64 {
    (acc ^ xx_round(0, v)).wrapping_mul(P1).wrapping_add(P4)
}

/// Streaming XXH64 with seed 0.
#[derive(Clone)]
struct Xxh64 {
    v: [u64; 4],
    buf: [u8; 32],
    buf_len: usize,
    total: u64,
}

impl Xxh64 {
    fn new() -> Self {
        Self {
            v: [P1.wrapping_add(P2), P2, 0, 0u64.wrapping_sub(P1)],
            buf: [0; 32],
            buf_len: 0,
            total: 0,
        }
    }

    fn stripe(v: &mut [u64; 4], s: &[u8]) {
        v[0] = xx_round(v[0], u64_at(s, 0));
        v[1] = xx_round(v[1], u64_at(s, 8));
        v[2] = xx_round(v[2], u64_at(s, 16));
        v[3] = xx_round(v[3], u64_at(s, 24));
    }

    fn update(&mut self, mut data: &[u8]) {
        self.total += data.len() as u64;
        if self.buf_len > 0 {
            let take = (32 - self.buf_len).min(data.len());
            self.buf[self.buf_len..self.buf_len + take].copy_from_slice(&data[..take]);
            self.buf_len += take;
            data = &data[take..];
            if self.buf_len < 32 {
                return;
            }
            let buf = self.buf;
            Self::stripe(&mut self.v, &buf);
            self.buf_len = 0;
        }
        let mut chunks = data.chunks_exact(32);
        for s in &mut chunks {
            Self::stripe(&mut self.v, s);
        }
        let rest = chunks.remainder();
        self.buf[..rest.len()].copy_from_slice(rest);
        self.buf_len = rest.len();
    }

    fn finish(&self) -> u64 {
        let mut h = if self.total >= 32 {
            let v = self.v;
            let mut h = v[0]
                .rotate_left(1)
                .wrapping_add(v[1].rotate_left(7))
                .wrapping_add(v[2].rotate_left(12))
                .wrapping_add(v[3].rotate_left(18));
            for x in v {
                h = xx_merge(h, x);
            }
            h
        } else {
            P5
        };
        h = h.wrapping_add(self.total);
        let rest = &self.buf[..self.buf_len];
        let mut i = 0;
        while i + 8 <= rest.len() {
            h ^= xx_round(0, u64_at(rest, i));
            h = h.rotate_left(27).wrapping_mul(P1).wrapping_add(P4);
            i += 8;
        }
        if i + 4 <= rest.len() {
            h ^= u64::from(u32_at(rest, i)).wrapping_mul(P1);
            h = h.rotate_left(23).wrapping_mul(P2).wrapping_add(P3);
            i += 4;
        }
        while i < rest.len() {
            h ^= u64::from(rest[i]).wrapping_mul(P5);
            h = h.rotate_left(11).wrapping_mul(P1);
            i += 1;
        }
        h ^= h >> 33;
        h = h.wrapping_mul(P2);
        h ^= h >> 29;
        h = h.wrapping_mul(P3);
        h ^= h >> 32;
        h
    }
}

/// XXH64 (seed 0) of `data`.
pub fn xxh64(data: &[u8]) -> u64 {
    let mut h = Xxh64::new();
    h.update(data);
    h.finish()
}

// ---------------------------------------------------------------------------------------------
// writing

fn put_u32(out: &mut Vec<u8>, v: u32) {
    out.extend_from_slice(&v.to_le_bytes());
}

fn put_u64(out: &mut Vec<u8>, v: u64) {
    out.extend_from_slice(&v.to_le_bytes());
}

fn put_f64s(out: &mut Vec<u8>, vs: &[f64]) {
    out.reserve(vs.len() * 8);
    for v in vs {
        out.extend_from_slice(&v.to_le_bytes());
    }
}

fn metric_code(m: Metric) -> u8 {
    match m {
        Metric::ConfigEuclidean => 0,
        Metric::ConfigMax => 1,
        Metric::WorkspaceEuclidean => 2,
        Metric::WorkspaceMax => 3,
    }
}

fn encode_options(o: &RoadmapOptions, out: &mut Vec<u8>) {
    put_u64(out, o.samples as u64);
    let (tag, value) = match o.connection {
        Connection::KNearest(k) => (0u8, k.get() as u64),
        Connection::Radius(r) => (1, r.to_bits()),
        Connection::KStar => (2, 0),
    };
    out.push(tag);
    put_u64(out, value);
    out.push(metric_code(o.metric));
    let (tag, sigma) = match o.sampler {
        SamplerKind::Uniform => (0u8, None),
        SamplerKind::Gaussian { sigma } => (1, sigma),
        SamplerKind::Bridge { sigma } => (2, sigma),
    };
    out.push(tag);
    out.push(u8::from(sigma.is_some()));
    put_u64(out, sigma.unwrap_or(0.0).to_bits());
    out.push(match o.strategy {
        ConnectStrategy::Graph => 0,
        ConnectStrategy::Forest => 1,
    });
    put_u64(out, o.seed);
    put_u64(out, o.uniform_fraction.to_bits());
    put_u32(out, o.attempts_per_sample);
}

/// The prm-core version, NUL-padded to 16 bytes.
fn version_field() -> [u8; 16] {
    let mut v = [0u8; 16];
    let s = env!("CARGO_PKG_VERSION").as_bytes();
    let n = s.len().min(16);
    v[..n].copy_from_slice(&s[..n]);
    v
}

/// Component numbers by first appearance.
fn component_labels(r: &Roadmap) -> Vec<u32> {
    let n = r.node_count();
    let mut label_of_root = vec![u32::MAX; n];
    let mut next = 0u32;
    (0..n as u32)
        .map(|i| {
            let root = r.components_ref().find(i) as usize;
            if label_of_root[root] == u32::MAX {
                label_of_root[root] = next;
                next += 1;
            }
            label_of_root[root]
        })
        .collect()
}

/// Whether [`Roadmap::to_bytes_with`] and [`Roadmap::save_with`] store the landmark table
/// of the query search (a cache: a file without it is complete, and the first query after
/// loading computes it, about 40 ms at 10⁴ nodes and 0.5–6 s at 10⁵–10⁶).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SaveLandmarks {
    /// Computed first if the roadmap has none yet (what [`Roadmap::save`] does), with the
    /// query search its trial chooses (a few searches; see
    /// [`Heuristic::Landmarks`](super::Heuristic::Landmarks)).
    #[default]
    Compute,
    /// Stored only if already computed or loaded; else left out (`prm build` past its
    /// `--timeout`, which computing it would overrun by seconds on big roadmaps).
    IfReady,
}

impl Roadmap {
    /// The roadmap as the bytes of a roadmap file (see the [module docs](self)), with the
    /// opaque `scene` and `meta` blobs.
    ///
    /// The landmark table of the query search is stored too, computed first if it is not
    /// there yet ([`Roadmap::landmarks`]), with the query search its trial chooses.
    ///
    /// # Complexity
    /// One pass over the nodes and edges, `O(n + m)`, into one buffer of the file's size,
    /// plus the landmark table's computation if needed.
    pub fn to_bytes(&self, scene: &[u8], meta: &[u8]) -> Vec<u8> {
        self.to_bytes_with(scene, meta, SaveLandmarks::Compute)
    }

    /// [`to_bytes`](Self::to_bytes) with a choice of whether to compute the landmark table
    /// for the file ([`SaveLandmarks`]); a file without one is complete, and the first
    /// query after loading it computes the table.
    pub fn to_bytes_with(&self, scene: &[u8], meta: &[u8], mode: SaveLandmarks) -> Vec<u8> {
        let n = self.node_count();
        let m = self.edge_count();
        let landmarks = match mode {
            SaveLandmarks::Compute => {
                // with the search its trial chooses, so that a loaded table needs no trial
                let table = self.landmarks();
                table
                    .bidirectional
                    .get_or_init(|| self.bidirectional_pays(table));
                Some(table)
            }
            SaveLandmarks::IfReady => self.landmarks_if_ready(),
        };
        let stored_index = self.stored_query_index();
        let stored_keys: &[f64] = if self.key_metric.metric().needs_workspace() {
            &self.keys
        } else {
            &[]
        };
        let kinds: Vec<Kind> = KINDS
            .iter()
            .copied()
            .filter(|&k| k != Kind::QueryIndex || stored_index.is_some())
            .filter(|&k| k != Kind::Landmarks || landmarks.is_some())
            .collect();
        let len_of = |k: Kind| match k {
            Kind::Summary => SUMMARY_LEN,
            Kind::Options => OPTIONS_LEN,
            Kind::Scene => scene.len(),
            Kind::Meta => meta.len(),
            Kind::Nodes => self.configs.len() * 8,
            Kind::Keys => stored_keys.len() * 8,
            Kind::NodeStates => n,
            Kind::EdgeEnds | Kind::EdgeWeights => m * 8,
            Kind::EdgeStates => m,
            Kind::Components => n * 4,
            Kind::Landmarks => {
                landmarks.map_or(0, |l| LANDMARKS_HEAD + 8 + l.node_count() * l.count() * 2)
            }
            Kind::Settings => SETTINGS_LEN,
            Kind::QueryIndex => stored_index.as_ref().map_or(0, index_section_len),
        };
        let lens: Vec<usize> = kinds.iter().map(|&k| len_of(k)).collect();
        let table_end = HEADER_LEN + kinds.len() * ENTRY_LEN;
        let total = table_end + lens.iter().sum::<usize>();
        let mut out = Vec::with_capacity(total);
        out.extend_from_slice(&MAGIC);
        put_u32(&mut out, FORMAT_VERSION);
        put_u32(&mut out, kinds.len() as u32);
        put_u64(&mut out, total as u64);
        out.extend_from_slice(&version_field());
        put_u64(&mut out, 0); // flags
        put_u64(&mut out, 0); // header checksum, patched below
        put_u64(&mut out, 0); // reserved
        let mut offset = table_end;
        for (kind, &len) in kinds.iter().zip(&lens) {
            put_u32(&mut out, *kind as u32);
            put_u32(&mut out, 0);
            put_u64(&mut out, offset as u64);
            put_u64(&mut out, len as u64);
            put_u64(&mut out, 0); // checksum, patched below
            offset += len;
        }
        let mut starts = Vec::with_capacity(kinds.len());
        for &kind in &kinds {
            starts.push(out.len());
            match kind {
                Kind::Summary => {
                    let c = self.edge_state_counts();
                    put_u32(&mut out, self.dof as u32);
                    put_u32(&mut out, self.key_metric.group() as u32);
                    put_u32(&mut out, self.key_len as u32);
                    put_u32(
                        &mut out,
                        match self.checking {
                            EdgeChecking::Eager => 0,
                            EdgeChecking::Lazy => 1,
                        },
                    );
                    for v in [
                        n as u64,
                        m as u64,
                        self.component_sets() as u64,
                        c.valid,
                        c.invalid,
                        c.unchecked,
                        self.invalid_node_count() as u64,
                        self.samples_drawn,
                        self.enhance_rounds,
                    ] {
                        put_u64(&mut out, v);
                    }
                }
                Kind::Options => encode_options(&self.options, &mut out),
                Kind::Scene => out.extend_from_slice(scene),
                Kind::Meta => out.extend_from_slice(meta),
                Kind::Nodes => put_f64s(&mut out, &self.configs),
                Kind::Keys => put_f64s(&mut out, stored_keys),
                Kind::NodeStates => out.extend(self.node_states.iter().map(|s| s.to_byte())),
                Kind::EdgeEnds => {
                    for e in self.raw_edges() {
                        put_u32(&mut out, e.a);
                        put_u32(&mut out, e.b);
                    }
                }
                Kind::EdgeWeights => {
                    for (_, _, w) in self.edges() {
                        out.extend_from_slice(&w.to_le_bytes());
                    }
                }
                Kind::EdgeStates => out.extend(self.edge_states.iter().map(|s| s.to_byte())),
                Kind::Components => {
                    for l in component_labels(self) {
                        put_u32(&mut out, l);
                    }
                }
                Kind::Landmarks => {
                    // (listed only with a table)
                    let Some(landmarks) = landmarks else { continue };
                    put_u32(&mut out, landmarks.count() as u32);
                    put_u32(
                        &mut out,
                        match landmarks.bidirectional.get() {
                            None => LANDMARKS_QUANTISED,
                            Some(false) => LANDMARKS_QUANTISED_FORWARD,
                            Some(true) => LANDMARKS_QUANTISED_BIDIRECTIONAL,
                        },
                    );
                    put_u64(&mut out, landmarks.node_count() as u64);
                    put_u64(&mut out, landmarks.edge_count() as u64);
                    let (step, q) = landmarks.to_node_major();
                    out.extend_from_slice(&step.to_le_bytes());
                    for x in q {
                        out.extend_from_slice(&x.to_le_bytes());
                    }
                }
                Kind::Settings => {
                    put_u32(&mut out, self.rejected.to_code());
                    put_u32(
                        &mut out,
                        if self.weights.is_some() {
                            SETTINGS_OWN_WEIGHTS
                        } else {
                            0
                        },
                    );
                }
                Kind::QueryIndex => {
                    if let Some(stored) = &stored_index {
                        put_index_section(&mut out, stored);
                    }
                }
            }
        }
        starts.push(out.len());
        debug_assert_eq!(out.len(), total);
        for i in 0..kinds.len() {
            let sum = xxh64(&out[starts[i]..starts[i + 1]]);
            let at = HEADER_LEN + i * ENTRY_LEN + 24;
            out[at..at + 8].copy_from_slice(&sum.to_le_bytes());
        }
        let sum = header_checksum(&out[..48], &out[HEADER_LEN..table_end]);
        out[48..56].copy_from_slice(&sum.to_le_bytes());
        out
    }

    /// Writes the roadmap file to `w` (see [`to_bytes`](Self::to_bytes)); returns the bytes
    /// written.
    ///
    /// # Errors
    /// [`SaveRoadmapError::Io`] when writing fails.
    pub fn write_to(
        &self,
        w: &mut dyn Write,
        scene: &[u8],
        meta: &[u8],
    ) -> Result<u64, SaveRoadmapError> {
        let bytes = self.to_bytes(scene, meta);
        w.write_all(&bytes)?;
        w.flush()?;
        Ok(bytes.len() as u64)
    }

    /// Saves the roadmap file at `path` atomically: the bytes go to a hidden temporary file in
    /// the same folder (`.NAME.PID.tmp`), which is flushed, synced and renamed over `path`,
    /// so that a crash at any moment leaves the old file or the new one. Returns the file
    /// size.
    ///
    /// A file already at `path` is replaced only when it is a roadmap file (or empty), see
    /// [`check_roadmap_target`].
    ///
    /// # Errors
    /// [`SaveRoadmapError`] when the file cannot be written ([`SaveRoadmapError::NotARoadmap`]
    /// when a file that is not a roadmap is there); the temporary file is removed.
    pub fn save(&self, path: &Path, scene: &[u8], meta: &[u8]) -> Result<u64, SaveRoadmapError> {
        self.save_with(path, scene, meta, SaveLandmarks::Compute)
    }

    /// [`save`](Self::save) with a choice of whether to compute the landmark table for the
    /// file ([`SaveLandmarks`]).
    ///
    /// # Errors
    /// As [`save`](Self::save).
    pub fn save_with(
        &self,
        path: &Path,
        scene: &[u8],
        meta: &[u8],
        landmarks: SaveLandmarks,
    ) -> Result<u64, SaveRoadmapError> {
        check_roadmap_target(path)?;
        let bytes = self.to_bytes_with(scene, meta, landmarks);
        write_atomic(path, &bytes)?;
        Ok(bytes.len() as u64)
    }

    /// Loads a roadmap file from memory (see the [module docs](self)).
    ///
    /// # Errors
    /// [`LoadRoadmapError`] for anything that is not a well-formed roadmap file of a
    /// supported version.
    ///
    /// # Complexity
    /// `O(b)` to check `b` bytes, plus `O(n log n + m)` to rebuild the roadmap.
    pub fn from_bytes(bytes: &[u8]) -> Result<LoadedRoadmap, LoadRoadmapError> {
        let table = parse_table(
            bytes.get(..HEADER_LEN).unwrap_or(bytes),
            bytes.get(HEADER_LEN..).unwrap_or(&[]),
            bytes.len() as u64,
        )?;
        if bytes.len() as u64 > table.file_len {
            return Err(LoadRoadmapError::TrailingBytes {
                expected: table.file_len,
                found: bytes.len() as u64,
            });
        }
        // every section's checksum at once (in parallel with rayon): they are independent
        let slice = |e: &Entry| bytes.get(e.offset as usize..(e.offset + e.len) as usize);
        let check = |e: &Option<Entry>| {
            e.as_ref()
                .is_some_and(|e| slice(e).is_some_and(|s| xxh64(s) == e.checksum))
        };
        #[cfg(feature = "rayon")]
        let sound: Vec<bool> = {
            use rayon::prelude::*;
            table.entries.par_iter().map(check).collect()
        };
        #[cfg(not(feature = "rayon"))]
        let sound: Vec<bool> = table.entries.iter().map(check).collect();
        let section = |k: Kind| -> Result<&[u8], LoadRoadmapError> {
            let e = table.entry(k)?;
            // parse_table checked offset + len <= file_len == bytes.len()
            let s = slice(&e)
                .ok_or_else(|| LoadRoadmapError::Corrupt(format!("{} section", k.name())))?;
            if !sound[k as usize - 1] {
                return Err(LoadRoadmapError::SectionChecksum { section: k.name() });
            }
            Ok(s)
        };
        let summary = parse_summary(section(Kind::Summary)?)?;
        let options = parse_options(section(Kind::Options)?)?;
        let scene = section(Kind::Scene)?.to_vec();
        let meta = section(Kind::Meta)?.to_vec();
        let n = summary.nodes;
        let m = summary.edges;
        let workspace = options.metric.needs_workspace();
        let sized = |k: Kind, count: u64, width: u64| -> Result<&[u8], LoadRoadmapError> {
            let s = section(k)?;
            let expected = count.saturating_mul(width);
            if s.len() as u64 != expected {
                return Err(LoadRoadmapError::SectionSize {
                    section: k.name(),
                    len: s.len() as u64,
                    expected,
                });
            }
            Ok(s)
        };
        let dof = summary.dof as u64;
        let nodes = f64s(sized(Kind::Nodes, n, dof.saturating_mul(8))?);
        let key_count = if workspace { n } else { 0 };
        let keys = f64s(sized(
            Kind::Keys,
            key_count,
            (summary.key_len as u64).saturating_mul(8),
        )?);
        let node_states = sized(Kind::NodeStates, n, 1)?
            .iter()
            .enumerate()
            .map(|(i, &b)| {
                NodeState::from_byte(b)
                    .ok_or_else(|| LoadRoadmapError::Corrupt(format!("node {i} has state {b}")))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let ends = sized(Kind::EdgeEnds, m, 8)?;
        let weights = sized(Kind::EdgeWeights, m, 8)?;
        let edges: Vec<(u32, u32, f64)> = ends
            .chunks_exact(8)
            .zip(weights.chunks_exact(8))
            .map(|(e, w)| (u32_at(e, 0), u32_at(e, 4), f64::from_bits(u64_at(w, 0))))
            .collect();
        let edge_states = sized(Kind::EdgeStates, m, 1)?
            .iter()
            .enumerate()
            .map(|(i, &b)| {
                EdgeState::from_byte(b)
                    .ok_or_else(|| LoadRoadmapError::Corrupt(format!("edge {i} has state {b}")))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let labels = sized(Kind::Components, n, 4)?;
        let optional = |k: Kind| -> Result<Option<&[u8]>, LoadRoadmapError> {
            match table.entry(k) {
                Ok(_) => section(k).map(Some),
                Err(_) => Ok(None),
            }
        };
        let (rejected_edges, flags) = match optional(Kind::Settings)? {
            None => (RejectedEdges::Discard, 0),
            Some(b) => parse_settings(b)?,
        };
        // the landmark table and the query index are caches: damaged (a wrong checksum) or
        // unparsable, they are ignored and made again when needed
        let cache = |k: Kind| table.entry(k).ok().and_then(|_| section(k).ok());
        let landmarks = cache(Kind::Landmarks).and_then(parse_landmarks);
        let index_section = cache(Kind::QueryIndex);
        let query_index = index_section.and_then(parse_index);
        let parts = RoadmapParts {
            dof: summary.dof,
            options: options.clone(),
            key_group: summary.key_group,
            key_len: summary.key_len,
            nodes,
            keys,
            edges,
            samples_drawn: summary.samples_drawn,
            enhance_rounds: summary.enhance_rounds,
            edge_states,
            node_states,
            checking: summary.checking,
            rejected_edges,
        };
        if workspace && parts.key_group == 0 {
            return Err(LoadRoadmapError::Corrupt(
                "the workspace key group is 0".into(),
            ));
        }
        let mut roadmap = Roadmap::from_parts(parts)?;
        // weights that are not the metric lengths of their ends are the roadmap's own only
        // when the file says so (all zero, say, they gave longer paths silently)
        if flags & SETTINGS_OWN_WEIGHTS == 0 {
            check_metric_weights(&mut roadmap)?;
        }
        let mut ignored = Vec::new();
        // a table that is not consistent with the edges could make A* return a longer path
        let landmarks = landmarks.filter(|table| landmarks_consistent(&roadmap, table));
        let landmarks_kept = landmarks.is_some_and(|table| roadmap.install_landmarks(table));
        if table.entry(Kind::Landmarks).is_ok() && !landmarks_kept {
            ignored.push(IgnoredCache::Landmarks);
        }
        // the stored components and counts must agree with what the edges say
        let counts = roadmap.edge_state_counts();
        if counts != summary.states || roadmap.invalid_node_count() as u64 != summary.invalid_nodes
        {
            return Err(LoadRoadmapError::Corrupt(
                "the edge and node state counts disagree with the summary".into(),
            ));
        }
        if roadmap.component_sets() as u64 != summary.components
            || labels
                .chunks_exact(4)
                .map(|c| u32_at(c, 0))
                .ne(component_labels(&roadmap))
        {
            return Err(LoadRoadmapError::Corrupt(
                "the stored components disagree with the edges".into(),
            ));
        }
        if let Some(stored) = query_index {
            roadmap.install_query_index(&stored);
        }
        if table.entry(Kind::QueryIndex).is_ok() && roadmap.query_index_decision().is_none() {
            ignored.push(IgnoredCache::QueryIndex);
        }
        // what was kept, not what the file claims
        let saved_index = roadmap.query_index_decision().map(|d| match d {
            Ok(i) => SavedIndex::Made {
                shortcuts: i.shortcuts as u64,
                bytes: index_section.map_or(0, |b| b.len() as u64),
            },
            Err(why) => SavedIndex::Declined(why),
        });
        let info = RoadmapInfo {
            format_version: table.version,
            prm_version: table.writer.clone(),
            file_len: table.file_len,
            dof: summary.dof,
            key_len: roadmap.key_len(),
            options,
            checking: summary.checking,
            nodes: n,
            edges: m,
            components: roadmap.component_count() as u64,
            edge_states: summary.states,
            invalid_nodes: summary.invalid_nodes,
            samples_drawn: summary.samples_drawn,
            enhance_rounds: summary.enhance_rounds,
            scene: scene.clone(),
            meta: meta.clone(),
            query_index: saved_index,
        };
        Ok(LoadedRoadmap {
            roadmap,
            scene,
            meta,
            info,
            ignored,
        })
    }

    /// Loads the roadmap file at `path`.
    ///
    /// # Errors
    /// [`LoadRoadmapError`] when the file cannot be read or is not a well-formed roadmap file
    /// of a supported version.
    ///
    /// # Complexity
    /// The header and section table are read and checked first (the magic, the version, the
    /// checksum, the length they state against the file's size), so that a file that is not
    /// a roadmap, or not of the size its header states, is refused after reading a few bytes;
    /// only then is the whole file read, as [`Roadmap::from_bytes`].
    pub fn load(path: &Path) -> Result<LoadedRoadmap, LoadRoadmapError> {
        let mut opened = open_checked(path)?;
        let len = usize::try_from(opened.table.file_len).map_err(|_| {
            std::io::Error::new(
                std::io::ErrorKind::OutOfMemory,
                "the file does not fit in memory",
            )
        })?;
        let mut bytes = Vec::new();
        bytes.try_reserve_exact(len).map_err(|_| {
            std::io::Error::new(
                std::io::ErrorKind::OutOfMemory,
                "the file does not fit in memory",
            )
        })?;
        bytes.extend_from_slice(&opened.header);
        bytes.extend_from_slice(&opened.table_bytes);
        let rest = opened.table.file_len - bytes.len() as u64;
        (&mut opened.file).take(rest).read_to_end(&mut bytes)?;
        if (bytes.len() as u64) < opened.table.file_len {
            // (the file shrank while it was read)
            return Err(LoadRoadmapError::Truncated {
                expected: opened.table.file_len,
                found: bytes.len() as u64,
            });
        }
        Self::from_bytes(&bytes)
    }
}

/// Checks that every edge weight of `roadmap` (just made from a file's parts) is the metric
/// distance of its ends' keys: [`Roadmap::from_parts`] keeps weights that are not, as weights
/// of the roadmap's own, which only a file that says so may hold.
fn check_metric_weights(roadmap: &mut Roadmap) -> Result<(), LoadRoadmapError> {
    let Some(weights) = roadmap.weights.as_ref() else {
        return Ok(());
    };
    let bad = weights.iter().enumerate().find_map(|(i, &w)| {
        let e = roadmap.edges[i];
        let d = roadmap
            .key_metric
            .distance(roadmap.key(e.a), roadmap.key(e.b));
        (d.to_bits() != w.to_bits()).then_some((i, w, d))
    });
    if let Some((edge, weight, distance)) = bad {
        return Err(LoadRoadmapError::EdgeWeight {
            edge,
            weight,
            distance,
        });
    }
    // (every weight is its metric distance, bit for bit: none needs keeping)
    roadmap.weights = None;
    Ok(())
}

/// Whether a stored landmark table fits the edges of `roadmap`: for every usable edge
/// `(u, v)` and every landmark `L`, `|d(L, u) - d(L, v)| <= w(u, v)` up to the rounding of the
/// stored values (the [`MARGIN_STEPS`](super::landmarks) the heuristic subtracts). A table
/// computed from the edges always fits; one that does not (a scaled step, values of another
/// roadmap) could give an inadmissible A* heuristic, hence a longer path, and is left out as
/// a damaged cache.
///
/// The check is per edge: it bounds the overestimate of the heuristic by the rounding
/// margin of each edge of a path, and does not prove the table exact (that takes its
/// Dijkstra runs again).
///
/// # Complexity
/// `O(m count)`, one pass over the edges.
fn landmarks_consistent(roadmap: &Roadmap, table: &StoredLandmarks) -> bool {
    let count = table.count;
    if table.nodes != roadmap.node_count() || table.edges != roadmap.edge_count() || count == 0 {
        return true; // not installed anyway (install_landmarks says so)
    }
    let usable = |e: usize| roadmap.edge_states[e] != EdgeState::Invalid;
    match &table.values {
        StoredValues::Quantised { step, q } => {
            if !(step.is_finite() && *step >= 0.0) {
                return false;
            }
            if *step == 0.0 {
                return true; // a zero heuristic
            }
            let inv = 1.0 / step;
            let fits = |e: usize| {
                if !usable(e) {
                    return true;
                }
                let x = roadmap.edges[e];
                let (a, b) = (x.a as usize * count, x.b as usize * count);
                let (ra, rb) = (&q[a..a + count], &q[b..b + count]);
                let h = super::landmarks::largest_difference(ra, rb);
                // (a relative 1e-9 for the rounding of w / step itself)
                let allowed = roadmap.edge_weight(e) * inv * (1.0 + 1e-9) + LANDMARK_MARGIN;
                f64::from(h) <= allowed
            };
            all_edges(roadmap.edge_count(), fits)
        }
        StoredValues::F32(d) => {
            let fits = |e: usize| {
                if !usable(e) {
                    return true;
                }
                let x = roadmap.edges[e];
                let (a, b) = (x.a as usize * count, x.b as usize * count);
                let w = roadmap.edge_weight(e);
                d[a..a + count].iter().zip(&d[b..b + count]).all(|(x, y)| {
                    let (x, y) = (f64::from(*x), f64::from(*y));
                    // (f32 rounding of both values, relative 2^-24 each)
                    (x - y).abs() <= w * (1.0 + 1e-9) + x.abs().max(y.abs()) * 2f64.powi(-22)
                })
            };
            all_edges(roadmap.edge_count(), fits)
        }
    }
}

/// The rounding margin, in quantisation steps, a stored landmark difference may exceed an
/// edge's weight by: half a step for each value and `f32` rounding (as the heuristic's
/// margin in `landmarks.rs`).
const LANDMARK_MARGIN: f64 = 1.01;

/// Whether `fits` holds for every edge index below `m` (in parallel with rayon).
fn all_edges(m: usize, fits: impl Fn(usize) -> bool + Sync + Send) -> bool {
    #[cfg(feature = "rayon")]
    {
        use rayon::prelude::*;
        (0..m).into_par_iter().with_min_len(4096).all(fits)
    }
    #[cfg(not(feature = "rayon"))]
    {
        (0..m).all(fits)
    }
}

/// Checks that every node `roadmap` holds as usable (not [`NodeState::Invalid`]) lies inside
/// the bounds of `space`, the space the roadmap was built in (for the CLI, the space of the
/// scene embedded in the file). A node outside was moved there: nothing the planner writes
/// puts one there (a revalidation against smaller bounds marks it invalid).
///
/// # Errors
/// [`LoadRoadmapError::NodeOutOfBounds`] naming the first such node, and
/// [`LoadRoadmapError::Corrupt`] when `space` has another dimension.
///
/// # Complexity
/// `O(n dof)`.
pub fn check_bounds(roadmap: &Roadmap, space: &crate::ConfigSpace) -> Result<(), LoadRoadmapError> {
    let dof = roadmap.dof();
    if space.dof() != dof {
        return Err(LoadRoadmapError::Corrupt(format!(
            "the roadmap has {dof} coordinates per node but its space has {}",
            space.dof()
        )));
    }
    match roadmap.node_out_of(space) {
        Some((node, coordinate, value)) => Err(LoadRoadmapError::NodeOutOfBounds {
            node,
            coordinate,
            value,
        }),
        None => Ok(()),
    }
}

/// A roadmap file opened for reading, with its header and section table read and checked.
struct OpenedFile {
    file: std::fs::File,
    /// The file's size.
    actual: u64,
    /// The 64 header bytes.
    header: Vec<u8>,
    /// The section table's bytes.
    table_bytes: Vec<u8>,
    table: Table,
}

/// Opens the roadmap file at `path` and checks what its first bytes say before anything
/// else is read: only a regular file is opened (a pipe would block, `/dev/zero` never ends),
/// then the header (magic, version), the section table and its checksum, and the length the
/// header states against the file's size. Shared by [`Roadmap::load`] and [`read_info`].
fn open_checked(path: &Path) -> Result<OpenedFile, LoadRoadmapError> {
    // (metadata follows links; a pipe is refused before it is opened, which would block)
    if !std::fs::metadata(path)?.is_file() {
        return Err(LoadRoadmapError::NotAFile);
    }
    let mut f = std::fs::File::open(path)?;
    let meta = f.metadata()?;
    if !meta.is_file() {
        return Err(LoadRoadmapError::NotAFile);
    }
    let actual = meta.len();
    let mut header = Vec::with_capacity(HEADER_LEN);
    (&mut f).take(HEADER_LEN as u64).read_to_end(&mut header)?;
    if header.len() < HEADER_LEN {
        return Err(LoadRoadmapError::TooShort { len: actual });
    }
    check_magic_and_version(&header)?;
    let count = u64::from(u32_at(&header, 12));
    // the table must fit in the file before anything is allocated for it
    let table_len = count.saturating_mul(ENTRY_LEN as u64);
    let mut table_bytes = Vec::new();
    if table_len <= actual - HEADER_LEN as u64 {
        (&mut f).take(table_len).read_to_end(&mut table_bytes)?;
    }
    let table = parse_table(&header, &table_bytes, actual)?;
    if actual > table.file_len {
        return Err(LoadRoadmapError::TrailingBytes {
            expected: table.file_len,
            found: actual,
        });
    }
    Ok(OpenedFile {
        file: f,
        actual,
        header,
        table_bytes,
        table,
    })
}

/// Reads what a roadmap file holds from its header, section table and small sections
/// (summary, options, scene, metadata), without reading the nodes and edges.
///
/// # Errors
/// [`LoadRoadmapError`] when the file cannot be read, or its header, table or small sections
/// are malformed (the big sections are not checked).
///
/// # Complexity
/// Reads `O(64 + 32 s + scene + meta)` bytes, whatever the roadmap's size.
pub fn read_info(path: &Path) -> Result<RoadmapInfo, LoadRoadmapError> {
    let OpenedFile {
        file: mut f,
        actual,
        table,
        ..
    } = open_checked(path)?;
    let mut read = |k: Kind| -> Result<Vec<u8>, LoadRoadmapError> {
        let e = table.entry(k)?;
        f.seek(SeekFrom::Start(e.offset))?;
        let mut buf = Vec::new();
        (&mut f).take(e.len).read_to_end(&mut buf)?;
        if buf.len() as u64 != e.len {
            return Err(LoadRoadmapError::Truncated {
                expected: table.file_len,
                found: actual,
            });
        }
        if xxh64(&buf) != e.checksum {
            return Err(LoadRoadmapError::SectionChecksum { section: k.name() });
        }
        Ok(buf)
    };
    let summary = parse_summary(&read(Kind::Summary)?)?;
    let options = parse_options(&read(Kind::Options)?)?;
    let scene = read(Kind::Scene)?;
    let meta = read(Kind::Meta)?;
    let query_index = match table.entry(Kind::QueryIndex) {
        Ok(e) => {
            f.seek(SeekFrom::Start(e.offset))?;
            let mut head = Vec::new();
            (&mut f)
                .take(e.len.min((INDEX_HEAD + INDEX_SIZES) as u64))
                .read_to_end(&mut head)?;
            saved_index_of(&head, e.len, summary.nodes, summary.edges)
        }
        Err(_) => None,
    };
    Ok(RoadmapInfo {
        format_version: table.version,
        prm_version: table.writer,
        file_len: table.file_len,
        dof: summary.dof,
        key_len: summary.key_len,
        options,
        checking: summary.checking,
        nodes: summary.nodes,
        edges: summary.edges,
        // the file counts every invalid node (always alone) as a component of its own
        components: summary.components.saturating_sub(summary.invalid_nodes),
        edge_states: summary.states,
        invalid_nodes: summary.invalid_nodes,
        samples_drawn: summary.samples_drawn,
        enhance_rounds: summary.enhance_rounds,
        scene,
        meta,
        query_index,
    })
}

/// What the first bytes `head` of a query index section of `len` bytes say, if it was made
/// for a roadmap of `nodes` and `edges`.
fn saved_index_of(head: &[u8], len: u64, nodes: u64, edges: u64) -> Option<SavedIndex> {
    let h = head.get(..INDEX_HEAD)?;
    if u64_at(h, 8) != nodes || u64_at(h, 16) != edges {
        return None;
    }
    match u32_at(h, 0) {
        INDEX_MADE => Some(SavedIndex::Made {
            shortcuts: u64_at(head.get(INDEX_HEAD..INDEX_HEAD + INDEX_SIZES)?, 0),
            bytes: len,
        }),
        INDEX_DOES_NOT_CONTRACT => Some(SavedIndex::Declined(QueryIndexDeclined::DoesNotContract)),
        INDEX_NOT_FASTER => Some(SavedIndex::Declined(QueryIndexDeclined::NotFaster)),
        INDEX_TOO_MANY_DIMENSIONS => {
            Some(SavedIndex::Declined(QueryIndexDeclined::TooManyDimensions))
        }
        _ => None,
    }
}

/// Symbolic links [`write_atomic`] follows before it gives up (as the system does, with
/// `ELOOP`, for a loop of links).
const MAX_LINKS: usize = 40;

/// Writes `bytes` to `path` atomically: a hidden temporary file in the same folder
/// (`.NAME.PID.tmp`), flushed and synced, then renamed over `path`; the folder is synced
/// where the platform allows it. A symbolic link at `path` is written through: the file it
/// names is replaced and the link stays.
///
/// # Errors
/// [`SaveRoadmapError`] when any step fails (the temporary file is removed), and
/// [`SaveRoadmapError::NotAFile`] when a folder, a device or anything but a regular file is
/// at `path`.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), SaveRoadmapError> {
    // a symbolic link is written through (the file it names is replaced, the link stays),
    // and only a regular file is ever replaced
    let mut resolved = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match std::fs::symlink_metadata(&resolved) {
            Ok(m) if m.file_type().is_symlink() => {
                let target = std::fs::read_link(&resolved)?;
                resolved = match resolved.parent() {
                    Some(dir) if target.is_relative() => dir.join(target),
                    _ => target,
                };
            }
            Ok(m) if !m.is_file() => return Err(SaveRoadmapError::NotAFile),
            _ => break,
        }
    }
    if std::fs::symlink_metadata(&resolved).is_ok_and(|m| m.file_type().is_symlink()) {
        return Err(std::io::Error::other("too many levels of symbolic links").into());
    }
    let path = resolved.as_path();
    let name = path.file_name().ok_or(SaveRoadmapError::NoFileName)?;
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    };
    // a file this user may not write is not replaced behind its back
    if let Err(e) = std::fs::OpenOptions::new().write(true).open(path)
        && e.kind() == std::io::ErrorKind::PermissionDenied
    {
        return Err(SaveRoadmapError::WriteProtected);
    }
    let name = name.to_string_lossy();
    let stem = temp_stem(&name);
    let tmp = dir.join(format!(".{stem}.{}.tmp", std::process::id()));
    // a file replaced keeps its permissions (the new one would otherwise get the defaults)
    let keep = std::fs::metadata(path).ok().map(|m| m.permissions());
    let result = (|| -> std::io::Result<()> {
        let mut f = std::fs::File::create(&tmp)?;
        if let Some(p) = keep {
            f.set_permissions(p)?;
        }
        f.write_all(bytes)?;
        f.flush()?;
        f.sync_all()?;
        drop(f);
        std::fs::rename(&tmp, path)?;
        if let Ok(d) = std::fs::File::open(&dir) {
            let _ = d.sync_all();
        }
        Ok(())
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    } else {
        remove_stale_temps(&dir, stem);
    }
    Ok(result?)
}

/// The part of a temporary file's name `.STEM.PID.tmp` that comes from the target's name: all
/// of it, or its first [`TEMP_STEM`] bytes for a long name, so that the temporary name stays
/// within the 255 bytes file systems allow (a legal 248-byte name failed after the work).
fn temp_stem(name: &str) -> &str {
    if name.len() <= TEMP_STEM {
        return name;
    }
    let mut end = TEMP_STEM;
    while !name.is_char_boundary(end) {
        end -= 1;
    }
    &name[..end]
}

/// Bytes of a target's name kept in its temporary file's name (with the dot, the process id
/// of up to 20 digits and `.tmp`: at most 227 bytes).
const TEMP_STEM: usize = 200;

/// Removes the temporary files `.NAME.PID.tmp` in `dir` (`NAME` a [`temp_stem`]) that writes
/// of `NAME` by processes
/// no longer running left behind (a write killed between creating and renaming its file):
/// only where the system lists its processes in `/proc`, and never a file of a running
/// process (another write of the same file may be under way). Errors are ignored: the file
/// written is already in place.
fn remove_stale_temps(dir: &Path, name: &str) {
    let proc = Path::new("/proc");
    if !proc.join("self").exists() {
        return;
    }
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let prefix = format!(".{name}.");
    for entry in entries.flatten() {
        let file = entry.file_name();
        let Some(pid) = file
            .to_str()
            .and_then(|f| f.strip_prefix(&prefix))
            .and_then(|rest| rest.strip_suffix(".tmp"))
            .filter(|pid| !pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit()))
        else {
            continue;
        };
        let alive = proc.join(pid).exists();
        if !alive && pid.parse::<u32>().is_ok_and(|p| p != std::process::id()) {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

// ---------------------------------------------------------------------------------------------
// reading

fn header_checksum(head: &[u8], table: &[u8]) -> u64 {
    let mut h = Xxh64::new();
    h.update(head);
    h.update(table);
    h.finish()
}

fn f64s(b: &[u8]) -> Vec<f64> {
    b.chunks_exact(8)
        .map(|c| f64::from_bits(u64_at(c, 0)))
        .collect()
}

#[derive(Clone, Copy)]
struct Entry {
    offset: u64,
    len: u64,
    checksum: u64,
}

struct Table {
    version: u32,
    writer: String,
    file_len: u64,
    entries: [Option<Entry>; KINDS.len()],
}

impl Table {
    fn entry(&self, k: Kind) -> Result<Entry, LoadRoadmapError> {
        self.entries[k as usize - 1].ok_or(LoadRoadmapError::MissingSection { section: k.name() })
    }
}

/// Checks the magic bytes and the format version.
fn check_magic_and_version(header: &[u8]) -> Result<(), LoadRoadmapError> {
    if header.len() < HEADER_LEN {
        return Err(LoadRoadmapError::TooShort {
            len: header.len() as u64,
        });
    }
    if header[..8] != MAGIC {
        return Err(LoadRoadmapError::NotARoadmap);
    }
    let version = u32_at(header, 8);
    if version == 0 {
        return Err(LoadRoadmapError::UnknownVersion { found: version });
    }
    if version > FORMAT_VERSION {
        return Err(LoadRoadmapError::NewerVersion {
            found: version,
            supported: FORMAT_VERSION,
            writer: writer_of(header),
        });
    }
    Ok(())
}

fn writer_of(header: &[u8]) -> String {
    let field = &header[24..40];
    let end = field.iter().position(|&b| b == 0).unwrap_or(field.len());
    String::from_utf8_lossy(&field[..end]).into_owned()
}

/// Parses and checks the header and section table; `rest` holds at least the table bytes
/// (more is fine), `actual` is the file's length.
fn parse_table(header: &[u8], rest: &[u8], actual: u64) -> Result<Table, LoadRoadmapError> {
    if header.len() < HEADER_LEN {
        return Err(LoadRoadmapError::TooShort { len: actual });
    }
    check_magic_and_version(header)?;
    let version = u32_at(header, 8);
    let count = u32_at(header, 12) as usize;
    let file_len = u64_at(header, 16);
    // the checksum first, when the table is there to sum: a corrupted length field is
    // corruption, not truncation
    let table_len = (count as u64).saturating_mul(ENTRY_LEN as u64);
    if (rest.len() as u64) >= table_len
        && header_checksum(&header[..48], &rest[..table_len as usize]) != u64_at(header, 48)
    {
        return Err(LoadRoadmapError::HeaderChecksum);
    }
    if actual < file_len {
        return Err(LoadRoadmapError::Truncated {
            expected: file_len,
            found: actual,
        });
    }
    if table_len > file_len.saturating_sub(HEADER_LEN as u64) || (rest.len() as u64) < table_len {
        return Err(LoadRoadmapError::Corrupt(format!(
            "the header lists {count} sections, more than the file can hold"
        )));
    }
    let table = &rest[..table_len as usize];
    if header_checksum(&header[..48], table) != u64_at(header, 48) {
        return Err(LoadRoadmapError::HeaderChecksum);
    }
    let table_end = HEADER_LEN as u64 + table_len;
    let mut entries = [None; KINDS.len()];
    for (i, e) in table.chunks_exact(ENTRY_LEN).enumerate() {
        let kind = u32_at(e, 0);
        let offset = u64_at(e, 8);
        let len = u64_at(e, 16);
        let end = offset.checked_add(len);
        if offset < table_end || end.is_none_or(|end| end > file_len) {
            return Err(LoadRoadmapError::Corrupt(format!(
                "section {i} (kind {kind}) lies outside the file"
            )));
        }
        if let Some(k) = Kind::from_u32(kind) {
            let slot = &mut entries[k as usize - 1];
            if slot.is_some() {
                return Err(LoadRoadmapError::Corrupt(format!(
                    "the {} section appears twice",
                    k.name()
                )));
            }
            *slot = Some(Entry {
                offset,
                len,
                checksum: u64_at(e, 24),
            });
        }
    }
    Ok(Table {
        version,
        writer: writer_of(header),
        file_len,
        entries,
    })
}

/// The settings section: the rejected-edge policy and the flags.
fn parse_settings(b: &[u8]) -> Result<(RejectedEdges, u32), LoadRoadmapError> {
    if b.len() != SETTINGS_LEN {
        return Err(LoadRoadmapError::SectionSize {
            section: Kind::Settings.name(),
            len: b.len() as u64,
            expected: SETTINGS_LEN as u64,
        });
    }
    let code = u32_at(b, 0);
    let flags = u32_at(b, 4);
    if flags & !SETTINGS_OWN_WEIGHTS != 0 {
        return Err(LoadRoadmapError::Corrupt(format!(
            "unknown settings flags {flags:#x}"
        )));
    }
    RejectedEdges::from_code(code)
        .map(|r| (r, flags))
        .ok_or_else(|| LoadRoadmapError::Corrupt(format!("unknown rejected-edge code {code}")))
}

/// A query index decision as a roadmap file holds it (see [`Roadmap::prepare_queries`]).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct StoredIndex {
    /// Nodes of the roadmap it was made for.
    pub(crate) nodes: usize,
    /// Edges of the roadmap it was made for.
    pub(crate) edges: usize,
    /// The hierarchy by node id, or why there is none.
    pub(crate) decision: Result<StoredHierarchy, QueryIndexDeclined>,
}

/// The byte length of the query index section of `stored`.
fn index_section_len(stored: &StoredIndex) -> usize {
    match &stored.decision {
        Ok(h) => INDEX_HEAD + INDEX_SIZES + h.level.len() * 4 + h.start.len() * 4 + h.to.len() * 16,
        Err(_) => INDEX_HEAD,
    }
}

/// Appends the query index section of `stored`.
fn put_index_section(out: &mut Vec<u8>, stored: &StoredIndex) {
    put_u32(
        out,
        match &stored.decision {
            Ok(_) => INDEX_MADE,
            Err(QueryIndexDeclined::DoesNotContract) => INDEX_DOES_NOT_CONTRACT,
            Err(QueryIndexDeclined::NotFaster) => INDEX_NOT_FASTER,
            Err(QueryIndexDeclined::TooManyDimensions) => INDEX_TOO_MANY_DIMENSIONS,
        },
    );
    put_u32(out, 0);
    put_u64(out, stored.nodes as u64);
    put_u64(out, stored.edges as u64);
    if let Ok(h) = &stored.decision {
        put_u64(out, h.shortcuts as u64);
        put_u64(out, h.core as u64);
        put_u64(out, h.to.len() as u64);
        for v in h.level.iter().chain(&h.start).chain(&h.to).chain(&h.via) {
            put_u32(out, *v);
        }
        put_f64s(out, &h.weight);
    }
}

/// The query index section, `None` when it does not parse (queries then use A*, and
/// [`Roadmap::prepare_queries`] decides again, so a damaged index never stops a load).
fn parse_index(b: &[u8]) -> Option<StoredIndex> {
    let head = b.get(..INDEX_HEAD)?;
    let nodes = usize::try_from(u64_at(head, 8)).ok()?;
    let edges = usize::try_from(u64_at(head, 16)).ok()?;
    let declined = |why| {
        (b.len() == INDEX_HEAD).then_some(StoredIndex {
            nodes,
            edges,
            decision: Err(why),
        })
    };
    match u32_at(head, 0) {
        INDEX_DOES_NOT_CONTRACT => return declined(QueryIndexDeclined::DoesNotContract),
        INDEX_NOT_FASTER => return declined(QueryIndexDeclined::NotFaster),
        INDEX_TOO_MANY_DIMENSIONS => return declined(QueryIndexDeclined::TooManyDimensions),
        INDEX_MADE => {}
        _ => return None,
    }
    let sizes = b.get(INDEX_HEAD..INDEX_HEAD + INDEX_SIZES)?;
    let shortcuts = usize::try_from(u64_at(sizes, 0)).ok()?;
    let core = usize::try_from(u64_at(sizes, 8)).ok()?;
    let arcs = usize::try_from(u64_at(sizes, 16)).ok()?;
    // every count against the section's length before anything is allocated
    let body = &b[INDEX_HEAD + INDEX_SIZES..];
    let expected = nodes
        .checked_mul(8)?
        .checked_add(4)?
        .checked_add(arcs.checked_mul(16)?)?;
    if body.len() != expected {
        return None;
    }
    let u32s = |at: usize, count: usize| -> Vec<u32> {
        body[at..at + count * 4]
            .chunks_exact(4)
            .map(|c| u32_at(c, 0))
            .collect()
    };
    let level = u32s(0, nodes);
    let start = u32s(nodes * 4, nodes + 1);
    let to = u32s(nodes * 8 + 4, arcs);
    let via = u32s(nodes * 8 + 4 + arcs * 4, arcs);
    let weight = f64s(&body[nodes * 8 + 4 + arcs * 8..]);
    Some(StoredIndex {
        nodes,
        edges,
        decision: Ok(StoredHierarchy {
            level,
            start,
            to,
            via,
            weight,
            shortcuts,
            core,
        }),
    })
}

/// A landmark table as read from a file (node-major), before it is fitted to the roadmap.
#[derive(Clone, Debug)]
pub(crate) struct StoredLandmarks {
    pub(crate) count: usize,
    pub(crate) nodes: usize,
    pub(crate) edges: usize,
    pub(crate) values: StoredValues,
    /// The query search the table's trial chose, when the file says (encodings 2 and 3).
    pub(crate) bidirectional: Option<bool>,
}

/// The values of a stored landmark table, by encoding.
#[derive(Clone, Debug)]
pub(crate) enum StoredValues {
    /// `f32` distances (encoding 0).
    F32(Vec<f32>),
    /// Quantised distances and their step (encoding 1).
    Quantised { step: f64, q: Vec<u16> },
}

impl StoredLandmarks {
    /// Heap memory in bytes.
    pub(crate) fn memory_bytes(&self) -> usize {
        match &self.values {
            StoredValues::F32(d) => d.capacity() * 4,
            StoredValues::Quantised { q, .. } => q.capacity() * 2,
        }
    }
}

/// The landmark section, `None` when it does not parse (the table is then recomputed when a
/// query needs it, so a damaged table never stops a load).
fn parse_landmarks(b: &[u8]) -> Option<StoredLandmarks> {
    if b.len() < LANDMARKS_HEAD {
        return None;
    }
    let count = u32_at(b, 0) as usize;
    let encoding = u32_at(b, 4);
    let nodes = usize::try_from(u64_at(b, 8)).ok()?;
    let edges = usize::try_from(u64_at(b, 16)).ok()?;
    let body = &b[LANDMARKS_HEAD..];
    let values = nodes.checked_mul(count)?;
    if count == 0 {
        return None;
    }
    let values = match encoding {
        LANDMARKS_F32 if values.checked_mul(4)? == body.len() => StoredValues::F32(
            body.chunks_exact(4)
                .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
                .collect(),
        ),
        LANDMARKS_QUANTISED..=LANDMARKS_QUANTISED_BIDIRECTIONAL
            if values.checked_mul(2)?.checked_add(8)? == body.len() =>
        {
            StoredValues::Quantised {
                step: f64::from_le_bytes(body[..8].try_into().ok()?),
                q: body[8..]
                    .chunks_exact(2)
                    .map(|c| u16::from_le_bytes([c[0], c[1]]))
                    .collect(),
            }
        }
        _ => return None,
    };
    Some(StoredLandmarks {
        count,
        nodes,
        edges,
        values,
        bidirectional: match encoding {
            LANDMARKS_QUANTISED_FORWARD => Some(false),
            LANDMARKS_QUANTISED_BIDIRECTIONAL => Some(true),
            _ => None,
        },
    })
}

struct Summary {
    dof: usize,
    key_group: usize,
    key_len: usize,
    checking: EdgeChecking,
    nodes: u64,
    edges: u64,
    components: u64,
    states: StateCounts,
    invalid_nodes: u64,
    samples_drawn: u64,
    enhance_rounds: u64,
}

fn parse_summary(b: &[u8]) -> Result<Summary, LoadRoadmapError> {
    if b.len() != SUMMARY_LEN {
        return Err(LoadRoadmapError::SectionSize {
            section: Kind::Summary.name(),
            len: b.len() as u64,
            expected: SUMMARY_LEN as u64,
        });
    }
    let checking = match u32_at(b, 12) {
        0 => EdgeChecking::Eager,
        1 => EdgeChecking::Lazy,
        c => {
            return Err(LoadRoadmapError::Corrupt(format!(
                "unknown edge checking code {c}"
            )));
        }
    };
    let w = |i: usize| u64_at(b, 16 + 8 * i);
    let s = Summary {
        dof: u32_at(b, 0) as usize,
        key_group: u32_at(b, 4) as usize,
        key_len: u32_at(b, 8) as usize,
        checking,
        nodes: w(0),
        edges: w(1),
        components: w(2),
        states: StateCounts {
            valid: w(3),
            invalid: w(4),
            unchecked: w(5),
        },
        invalid_nodes: w(6),
        samples_drawn: w(7),
        enhance_rounds: w(8),
    };
    if s.dof == 0 {
        return Err(LoadRoadmapError::Corrupt("the dimension is 0".into()));
    }
    if s.nodes > super::MAX_NODES || s.edges > u64::from(u32::MAX) {
        return Err(LoadRoadmapError::Corrupt(format!(
            "the summary claims {} nodes and {} edges, more than a roadmap can hold",
            s.nodes, s.edges
        )));
    }
    Ok(s)
}

fn parse_options(b: &[u8]) -> Result<RoadmapOptions, LoadRoadmapError> {
    if b.len() != OPTIONS_LEN {
        return Err(LoadRoadmapError::SectionSize {
            section: Kind::Options.name(),
            len: b.len() as u64,
            expected: OPTIONS_LEN as u64,
        });
    }
    let bad = |what: &str, v: u64| LoadRoadmapError::Corrupt(format!("unknown {what} code {v}"));
    let samples = usize::try_from(u64_at(b, 0))
        .map_err(|_| LoadRoadmapError::Corrupt("the sample count does not fit".into()))?;
    let value = u64_at(b, 9);
    let connection = match b[8] {
        0 => Connection::KNearest(
            usize::try_from(value)
                .ok()
                .and_then(NonZeroUsize::new)
                .ok_or_else(|| bad("k", value))?,
        ),
        1 => Connection::Radius(f64::from_bits(value)),
        2 => Connection::KStar,
        t => return Err(bad("connection", u64::from(t))),
    };
    let metric = match b[17] {
        0 => Metric::ConfigEuclidean,
        1 => Metric::ConfigMax,
        2 => Metric::WorkspaceEuclidean,
        3 => Metric::WorkspaceMax,
        t => return Err(bad("metric", u64::from(t))),
    };
    let sigma = match b[19] {
        0 => None,
        1 => Some(f64::from_bits(u64_at(b, 20))),
        t => return Err(bad("sigma flag", u64::from(t))),
    };
    let sampler = match b[18] {
        0 => SamplerKind::Uniform,
        1 => SamplerKind::Gaussian { sigma },
        2 => SamplerKind::Bridge { sigma },
        t => return Err(bad("sampler", u64::from(t))),
    };
    let strategy = match b[28] {
        0 => ConnectStrategy::Graph,
        1 => ConnectStrategy::Forest,
        t => return Err(bad("connection strategy", u64::from(t))),
    };
    let o = RoadmapOptions {
        samples,
        connection,
        metric,
        sampler,
        strategy,
        seed: u64_at(b, 29),
        uniform_fraction: f64::from_bits(u64_at(b, 37)),
        attempts_per_sample: u32_at(b, 45),
    };
    o.validate()
        .map_err(|e| LoadRoadmapError::Parts(RoadmapPartsError::Options(e)))?;
    Ok(o)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The temporary file a killed write left is removed by the next write of the same
    /// file; one of a running process (pid 1), or of another file, is kept.
    #[test]
    fn stale_temporary_files_are_cleaned_up() {
        if !Path::new("/proc/self").exists() {
            return;
        }
        let dir = std::env::temp_dir().join(format!("prm-io-stale-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // pids above the kernel's largest (4194304) belong to no process
        let dead = dir.join(".x.roadmap.999999999.tmp");
        let running = dir.join(".x.roadmap.1.tmp");
        let other = dir.join(".y.roadmap.999999999.tmp");
        for f in [&dead, &running, &other] {
            std::fs::write(f, b"half").unwrap();
        }
        write_atomic(&dir.join("x.roadmap"), b"whole").unwrap();
        assert_eq!(std::fs::read(dir.join("x.roadmap")).unwrap(), b"whole");
        assert!(!dead.exists());
        assert!(running.exists() && other.exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A name too long for `.NAME.PID.tmp` (248 bytes, legal) is written all the same, and
    /// its stale temporary files are found by the same shortened name.
    #[test]
    fn long_names_are_written() {
        let dir = std::env::temp_dir().join(format!("prm-io-long-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let name = format!("{}.roadmap", "é".repeat(120));
        assert!(name.len() > 240 && name.len() <= 255);
        write_atomic(&dir.join(&name), b"whole").unwrap();
        assert_eq!(std::fs::read(dir.join(&name)).unwrap(), b"whole");
        assert!(temp_stem(&name).len() <= TEMP_STEM && name.starts_with(temp_stem(&name)));
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A file this user may not write is not replaced (a rename would have, as the folder
    /// is writable). Checked only where the user is not privileged (root writes any file).
    #[cfg(unix)]
    #[test]
    fn write_protected_files_are_not_replaced() {
        use std::os::unix::fs::PermissionsExt;
        let dir = std::env::temp_dir().join(format!("prm-io-ro-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("r.bin");
        std::fs::write(&f, b"old").unwrap();
        std::fs::set_permissions(&f, std::fs::Permissions::from_mode(0o444)).unwrap();
        let privileged = std::fs::OpenOptions::new().write(true).open(&f).is_ok();
        let r = write_atomic(&f, b"new");
        if privileged {
            assert!(r.is_ok());
        } else {
            assert!(matches!(r, Err(SaveRoadmapError::WriteProtected)), "{r:?}");
            assert_eq!(std::fs::read(&f).unwrap(), b"old");
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A file replaced keeps its permissions; a new one gets the defaults.
    #[cfg(unix)]
    #[test]
    fn replaced_files_keep_their_permissions() {
        use std::os::unix::fs::PermissionsExt;
        let dir = std::env::temp_dir().join(format!("prm-io-perm-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("r.bin");
        std::fs::write(&f, b"old").unwrap();
        std::fs::set_permissions(&f, std::fs::Permissions::from_mode(0o640)).unwrap();
        write_atomic(&f, b"new").unwrap();
        assert_eq!(std::fs::read(&f).unwrap(), b"new");
        let mode = std::fs::metadata(&f).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o640);
        // nothing left beside it
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn xxh64_matches_published_values() {
        assert_eq!(xxh64(b""), 0xEF46_DB37_51D8_E999);
        assert_eq!(xxh64(b"abc"), 0x44BC_2CF5_AD77_0999);
        assert_eq!(
            xxh64(b"Nobody inspects the spammish repetition"),
            0xFBCE_A83C_8A37_8BF1
        );
        // streaming in odd pieces gives the same hash
        let data: Vec<u8> = (0..1000u32).map(|i| (i * 7 + 3) as u8).collect();
        let mut h = Xxh64::new();
        for piece in data.chunks(13) {
            h.update(piece);
        }
        assert_eq!(h.finish(), xxh64(&data));
    }

    fn small() -> Roadmap {
        crate::roadmap::test_roadmaps::square(
            |q: &[f64]| (q[0] - 5.0).hypot(q[1] - 5.0) > 2.0,
            &RoadmapOptions::default().with_samples(60).with_seed(4),
        )
    }

    #[test]
    fn a_file_may_leave_the_landmark_table_out() {
        // a fresh roadmap has no table: IfReady leaves the section out, and the loaded
        // roadmap computes the same table at its first query
        let r = small();
        let without = r.to_bytes_with(b"s", b"m", SaveLandmarks::IfReady);
        assert!(
            r.landmarks_if_ready().is_none(),
            "IfReady computed the table"
        );
        let loaded = Roadmap::from_bytes(&without).unwrap();
        assert!(loaded.ignored.is_empty(), "{:?}", loaded.ignored);
        assert!(loaded.roadmap.landmarks_if_ready().is_none());
        assert_eq!(loaded.roadmap.search(0, 1), r.search(0, 1));
        assert_eq!(
            loaded.roadmap.landmarks().to_node_major(),
            r.landmarks().to_node_major()
        );
        // once computed, IfReady stores it as Compute does, byte for byte
        let with = r.to_bytes(b"s", b"m");
        assert!(with.len() > without.len());
        assert_eq!(r.to_bytes_with(b"s", b"m", SaveLandmarks::IfReady), with);
    }

    #[test]
    fn the_search_choice_is_saved_with_the_landmark_table() {
        // saving decides it (the trial), and the loaded table has it before any search
        let r = small();
        let bytes = r.to_bytes(b"s", b"m");
        let choice = *r
            .landmarks()
            .bidirectional
            .get()
            .expect("decided when saved");
        let loaded = Roadmap::from_bytes(&bytes).unwrap();
        assert!(loaded.ignored.is_empty(), "{:?}", loaded.ignored);
        assert_eq!(
            loaded.roadmap.landmarks().bidirectional.get(),
            Some(&choice)
        );
        assert_eq!(loaded.roadmap.search(0, 5), r.search(0, 5));
        // either choice round-trips (encodings 2 and 3), whatever the trial would say
        for forced in [false, true] {
            let r = small();
            r.landmarks().bidirectional.set(forced).unwrap();
            let loaded = Roadmap::from_bytes(&r.to_bytes(b"s", b"m")).unwrap();
            assert!(loaded.ignored.is_empty(), "{:?}", loaded.ignored);
            assert_eq!(
                loaded.roadmap.landmarks().bidirectional.get(),
                Some(&forced)
            );
            assert_eq!(loaded.roadmap.search(0, 5), r.search(0, 5));
        }
        // a table saved before its trial (IfReady, encoding 1) leaves it to the first search
        let r = small();
        let _ = r.landmarks();
        let loaded =
            Roadmap::from_bytes(&r.to_bytes_with(b"s", b"m", SaveLandmarks::IfReady)).unwrap();
        assert!(loaded.ignored.is_empty(), "{:?}", loaded.ignored);
        assert_eq!(loaded.roadmap.landmarks().bidirectional.get(), None);
        assert_eq!(loaded.roadmap.search(0, 5), r.search(0, 5));
    }

    #[test]
    fn options_round_trip() {
        let r = small();
        for o in [
            RoadmapOptions::default(),
            RoadmapOptions::default()
                .with_connection(Connection::Radius(0.75))
                .with_metric(Metric::WorkspaceMax)
                .with_sampler(SamplerKind::Bridge { sigma: Some(0.3) })
                .with_strategy(ConnectStrategy::Forest)
                .with_seed(u64::MAX),
            RoadmapOptions::default()
                .with_connection(Connection::KStar)
                .with_sampler(SamplerKind::Gaussian { sigma: None }),
        ] {
            let mut out = Vec::new();
            encode_options(&o, &mut out);
            assert_eq!(out.len(), OPTIONS_LEN);
            assert_eq!(parse_options(&out).unwrap(), o);
        }
        let _ = r;
    }

    #[test]
    fn clear_errors() {
        let r = small();
        let good = r.to_bytes(b"s", b"m");
        let back = Roadmap::from_bytes(&good).unwrap();
        assert_eq!(back.roadmap.to_parts(), r.to_parts());
        assert_eq!(
            (back.scene.as_slice(), back.meta.as_slice()),
            (&b"s"[..], &b"m"[..])
        );
        let err = |b: &[u8]| Roadmap::from_bytes(b).unwrap_err();
        assert!(matches!(
            err(&good[..10]),
            LoadRoadmapError::TooShort { .. }
        ));
        let mut b = good.clone();
        b[0] = b'X';
        assert!(matches!(err(&b), LoadRoadmapError::NotARoadmap));
        let mut b = good.clone();
        b[8..12].copy_from_slice(&2u32.to_le_bytes());
        let e = err(&b);
        assert!(matches!(e, LoadRoadmapError::NewerVersion { found: 2, .. }));
        assert!(e.to_string().contains("newer"), "{e}");
        assert!(matches!(
            err(&good[..good.len() - 3]),
            LoadRoadmapError::Truncated { .. }
        ));
        let mut b = good.clone();
        b.push(0);
        assert!(matches!(err(&b), LoadRoadmapError::TrailingBytes { .. }));
        let mut b = good.clone();
        let last = b.len() - 1;
        b[last] ^= 1;
        assert!(matches!(err(&b), LoadRoadmapError::SectionChecksum { .. }));
        let mut b = good.clone();
        b[70] ^= 1;
        assert!(matches!(err(&b), LoadRoadmapError::HeaderChecksum));
        // a corrupted length field is corruption, not truncation
        let mut b = good.clone();
        b[20] = 0x7f;
        assert!(matches!(err(&b), LoadRoadmapError::HeaderChecksum));
    }

    /// Patches a file so that its checksums are right again (to test the checks behind them).
    fn reseal(b: &mut [u8]) {
        let count = u32_at(b, 12) as usize;
        for i in 0..count {
            let at = HEADER_LEN + i * ENTRY_LEN;
            let (off, len) = (u64_at(b, at + 8) as usize, u64_at(b, at + 16) as usize);
            let sum = xxh64(&b[off..off + len]);
            b[at + 24..at + 32].copy_from_slice(&sum.to_le_bytes());
        }
        let table_end = HEADER_LEN + count * ENTRY_LEN;
        let sum = header_checksum(&b[..48], &b[HEADER_LEN..table_end]);
        b[48..56].copy_from_slice(&sum.to_le_bytes());
    }

    /// The bytes of the section of kind `k` (offset and length) in file `b`.
    fn section_at(b: &[u8], k: Kind) -> (usize, usize) {
        let count = u32_at(b, 12) as usize;
        (0..count)
            .map(|i| HEADER_LEN + i * ENTRY_LEN)
            .find(|&at| u32_at(b, at) == k as u32)
            .map(|at| (u64_at(b, at + 8) as usize, u64_at(b, at + 16) as usize))
            .expect("the section is there")
    }

    /// A query index section that was changed (checksums made right again) is ignored: the
    /// roadmap loads, without the index, and queries fall back to A*.
    #[test]
    fn a_tampered_query_index_is_ignored() {
        let r = crate::roadmap::test_roadmaps::wall(400, 8);
        assert!(r.hierarchy().is_some());
        let good = r.to_bytes(b"", b"");
        let (off, len) = section_at(&good, Kind::QueryIndex);
        let whole = Roadmap::from_bytes(&good).unwrap();
        assert_eq!(whole.ignored, []);
        let loaded = whole.roadmap;
        assert_eq!(loaded.query_index(), r.query_index());
        type Edit<'a> = Box<dyn Fn(&mut [u8]) + 'a>;
        let edits: [(&str, Edit); 4] = [
            (
                "a weight",
                Box::new(|b: &mut [u8]| b[off + len - 1] ^= 0x40),
            ),
            ("a status", Box::new(|b: &mut [u8]| b[off] = 9)),
            (
                "a level",
                Box::new(|b: &mut [u8]| {
                    let at = off + INDEX_HEAD + INDEX_SIZES;
                    let next = b[at + 4..at + 8].to_vec();
                    b[at..at + 4].copy_from_slice(&next);
                }),
            ),
            ("the node count", Box::new(|b: &mut [u8]| b[off + 8] ^= 1)),
        ];
        for (what, edit) in &edits {
            let mut b = good.clone();
            edit(&mut b);
            reseal(&mut b);
            let loaded = Roadmap::from_bytes(&b).unwrap_or_else(|e| panic!("{what}: {e}"));
            assert_eq!(loaded.roadmap.query_index(), None, "{what}");
            assert_eq!(loaded.ignored, [IgnoredCache::QueryIndex], "{what}");
            assert!(loaded.roadmap.search(0, 1).is_some(), "{what}");
        }
        // damaged (checksums left wrong), the caches are ignored too: the landmark table is
        // computed again, the index is gone
        for kind in [Kind::QueryIndex, Kind::Landmarks] {
            let (off, _) = section_at(&good, kind);
            let mut b = good.clone();
            b[off + 30] ^= 0x10;
            let loaded = Roadmap::from_bytes(&b).unwrap();
            let cache = match kind {
                Kind::QueryIndex => IgnoredCache::QueryIndex,
                _ => IgnoredCache::Landmarks,
            };
            assert_eq!(loaded.ignored, [cache]);
            let loaded = loaded.roadmap;
            assert_eq!(loaded.query_index().is_some(), kind != Kind::QueryIndex);
            assert_eq!(loaded.search(0, 1), r.search(0, 1));
            assert_eq!(
                loaded.landmarks().to_node_major(),
                r.landmarks().to_node_major()
            );
        }
    }

    #[test]
    fn absurd_counts_are_rejected_before_allocating() {
        let r = small();
        let good = r.to_bytes(b"", b"");
        // the summary is the first section, right after the table
        let summary = HEADER_LEN + u32_at(&good, 12) as usize * ENTRY_LEN;
        let mut b = good.clone();
        b[summary + 16..summary + 24].copy_from_slice(&1_000_000_000_000u64.to_le_bytes());
        reseal(&mut b);
        let e = Roadmap::from_bytes(&b).unwrap_err();
        assert!(matches!(e, LoadRoadmapError::Corrupt(_)), "{e}");
        let mut b = good.clone();
        b[summary + 16..summary + 24].copy_from_slice(&61u64.to_le_bytes());
        reseal(&mut b);
        let e = Roadmap::from_bytes(&b).unwrap_err();
        assert!(matches!(e, LoadRoadmapError::SectionSize { .. }), "{e}");
        let mut b = good.clone();
        b[12..16].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(matches!(
            Roadmap::from_bytes(&b).unwrap_err(),
            LoadRoadmapError::Corrupt(_)
        ));
        // a wrong stored component
        let mut b = good;
        let at = HEADER_LEN + (Kind::Components as usize - 1) * ENTRY_LEN;
        let last = (u64_at(&b, at + 8) + u64_at(&b, at + 16)) as usize - 4;
        b[last..last + 4].copy_from_slice(&999u32.to_le_bytes());
        reseal(&mut b);
        assert!(matches!(
            Roadmap::from_bytes(&b).unwrap_err(),
            LoadRoadmapError::Corrupt(_)
        ));
    }

    /// What is not a regular file is refused before it is read (a pipe blocked, `/dev/zero`
    /// allocated without end), and a file that is not a roadmap, or not of the length its
    /// header states, after its first bytes (a sparse 64 GiB file was read whole first).
    #[cfg(unix)]
    #[test]
    fn only_the_first_bytes_of_a_wrong_file_are_read() {
        let dir = tempfile_dir("first-bytes");
        for path in [Path::new("/dev/zero"), dir.as_path()] {
            assert!(matches!(
                Roadmap::load(path),
                Err(LoadRoadmapError::NotAFile)
            ));
            assert!(matches!(read_info(path), Err(LoadRoadmapError::NotAFile)));
        }
        let fifo = dir.join("ff");
        let made = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .is_ok_and(|s| s.success());
        if made {
            let (tx, rx) = std::sync::mpsc::channel();
            let f = fifo.clone();
            std::thread::spawn(move || {
                let _ = tx.send((
                    matches!(Roadmap::load(&f), Err(LoadRoadmapError::NotAFile)),
                    matches!(read_info(&f), Err(LoadRoadmapError::NotAFile)),
                ));
            });
            let got = rx.recv_timeout(std::time::Duration::from_secs(20));
            assert_eq!(got, Ok((true, true)), "a pipe is refused without blocking");
        }
        // sparse files (where the file system has them): nothing like their size is read
        let big = 64u64 << 30;
        let zeros = dir.join("zeros.rm");
        let f = std::fs::File::create(&zeros).unwrap();
        if f.set_len(big).is_ok() {
            let e = Roadmap::load(&zeros).unwrap_err();
            assert!(matches!(e, LoadRoadmapError::NotARoadmap), "{e}");
            let grown = dir.join("grown.rm");
            small().save(&grown, b"", b"").unwrap();
            let f = std::fs::OpenOptions::new()
                .write(true)
                .open(&grown)
                .unwrap();
            f.set_len(big).unwrap();
            let e = Roadmap::load(&grown).unwrap_err();
            assert!(
                matches!(e, LoadRoadmapError::TrailingBytes { found, .. } if found == big),
                "{e}"
            );
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A roadmap replaces a roadmap, an empty file or nothing, never another file (a scene
    /// given as `-o` was overwritten with binary data).
    #[test]
    fn only_a_roadmap_is_replaced_by_a_roadmap() {
        let dir = tempfile_dir("replace");
        let r = small();
        let toml = dir.join("other.toml");
        std::fs::write(&toml, "[robot]\nkind = \"point\"\n").unwrap();
        let e = r.save(&toml, b"", b"").unwrap_err();
        assert!(matches!(e, SaveRoadmapError::NotARoadmap), "{e}");
        assert!(matches!(
            check_roadmap_target(&toml),
            Err(SaveRoadmapError::NotARoadmap)
        ));
        assert_eq!(
            std::fs::read_to_string(&toml).unwrap(),
            "[robot]\nkind = \"point\"\n"
        );
        let short = dir.join("short.rm");
        std::fs::write(&short, &MAGIC[..3]).unwrap();
        assert!(matches!(
            r.save(&short, b"", b""),
            Err(SaveRoadmapError::NotARoadmap)
        ));
        let rm = dir.join("a.rm");
        check_roadmap_target(&rm).unwrap();
        r.save(&rm, b"", b"").unwrap();
        r.save(&rm, b"again", b"").unwrap();
        assert_eq!(Roadmap::load(&rm).unwrap().scene, b"again");
        let empty = dir.join("empty.rm");
        std::fs::write(&empty, b"").unwrap();
        r.save(&empty, b"", b"").unwrap();
        assert!(matches!(
            check_roadmap_target(&dir),
            Err(SaveRoadmapError::NotAFile)
        ));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Weights that are not the metric lengths of their edges are refused unless the file
    /// says the roadmap has its own (all set to 0 they were taken as the roadmap's own, and
    /// gave longer paths silently); a roadmap made from parts with its own weights still
    /// round-trips.
    #[test]
    fn edge_weights_are_the_metric_lengths_unless_the_file_says_otherwise() {
        let r = small();
        let good = r.to_bytes(b"", b"");
        assert!(
            Roadmap::from_bytes(&good)
                .unwrap()
                .roadmap
                .weights
                .is_none()
        );
        let (off, len) = section_at(&good, Kind::EdgeWeights);
        let mut b = good.clone();
        b[off..off + len].fill(0);
        reseal(&mut b);
        let e = Roadmap::from_bytes(&b).unwrap_err();
        assert!(
            matches!(e, LoadRoadmapError::EdgeWeight { edge: 0, weight, .. } if weight == 0.0),
            "{e}"
        );
        assert!(e.to_string().contains("edge 0 has weight 0"), "{e}");
        // one weight a little off
        let mut b = good.clone();
        let w = f64::from_bits(u64_at(&b, off + 8 * 3));
        b[off + 24..off + 32].copy_from_slice(&(w * 1.5).to_le_bytes());
        reseal(&mut b);
        assert!(matches!(
            Roadmap::from_bytes(&b),
            Err(LoadRoadmapError::EdgeWeight { edge: 3, .. })
        ));
        // the roadmap's own weights, said so in the settings
        let mut parts = r.to_parts();
        for e in &mut parts.edges {
            e.2 *= 2.0;
        }
        let own = Roadmap::from_parts(parts).unwrap();
        let bytes = own.to_bytes(b"", b"");
        let back = Roadmap::from_bytes(&bytes).unwrap().roadmap;
        assert_eq!(back.to_parts(), own.to_parts());
        // unknown settings flags are refused
        let (off, _) = section_at(&bytes, Kind::Settings);
        let mut b = bytes.clone();
        b[off + 4] = 6;
        reseal(&mut b);
        assert!(matches!(
            Roadmap::from_bytes(&b),
            Err(LoadRoadmapError::Corrupt(_))
        ));
    }

    /// A landmark table that does not fit the edges (its step multiplied by 50 gave an
    /// inadmissible heuristic and a path longer than the shortest) is left out as a damaged
    /// cache, and made again.
    #[test]
    fn an_inconsistent_landmark_table_is_left_out() {
        let r = crate::roadmap::test_roadmaps::wall(400, 8);
        let good = r.to_bytes(b"", b"");
        assert_eq!(Roadmap::from_bytes(&good).unwrap().ignored, []);
        let (off, _) = section_at(&good, Kind::Landmarks);
        let step = f64::from_bits(u64_at(&good, off + LANDMARKS_HEAD));
        assert!(step > 0.0);
        for factor in [50.0, 1.5] {
            let mut b = good.clone();
            b[off + LANDMARKS_HEAD..off + LANDMARKS_HEAD + 8]
                .copy_from_slice(&(step * factor).to_le_bytes());
            reseal(&mut b);
            let loaded = Roadmap::from_bytes(&b).unwrap();
            assert_eq!(loaded.ignored, [IgnoredCache::Landmarks], "x{factor}");
            assert_eq!(
                loaded.roadmap.landmarks().to_node_major(),
                r.landmarks().to_node_major()
            );
        }
    }

    /// Usable nodes outside the bounds of the roadmap's space are refused, naming the node;
    /// invalid ones (a revalidation against smaller bounds) are not.
    #[test]
    fn usable_nodes_lie_in_the_bounds() {
        let r = small();
        let whole = crate::ConfigSpace::new(vec![[0.0, 10.0], [0.0, 10.0]], 0.05).unwrap();
        check_bounds(&r, &whole).unwrap();
        let half = crate::ConfigSpace::new(vec![[0.0, 10.0], [0.0, 5.0]], 0.05).unwrap();
        let first = (0..r.node_count())
            .find(|&i| r.configs[2 * i + 1] > 5.0)
            .unwrap();
        let e = check_bounds(&r, &half).unwrap_err();
        assert!(
            matches!(e, LoadRoadmapError::NodeOutOfBounds { node, coordinate: 1, .. } if node == first),
            "{e}"
        );
        assert!(
            e.to_string()
                .starts_with(&format!("node {first} lies outside")),
            "{e}"
        );
        let mut parts = r.to_parts();
        for i in 0..r.node_count() {
            if parts.nodes[2 * i + 1] > 5.0 {
                parts.node_states[i] = NodeState::Invalid;
            }
        }
        for (k, &(a, b, _)) in parts.edges.iter().enumerate() {
            if parts.node_states[a as usize] == NodeState::Invalid
                || parts.node_states[b as usize] == NodeState::Invalid
            {
                parts.edge_states[k] = EdgeState::Invalid;
            }
        }
        check_bounds(&Roadmap::from_parts(parts).unwrap(), &half).unwrap();
        let three = crate::ConfigSpace::new(vec![[0.0, 1.0]; 3], 0.05).unwrap();
        assert!(check_bounds(&r, &three).is_err());
    }

    /// A count read from a file saturates (an enhancement-round count of `u64::MAX` wrapped
    /// to 0 after `--extend`).
    #[test]
    fn counts_from_a_file_saturate() {
        let mut parts = small().to_parts();
        parts.enhance_rounds = u64::MAX;
        parts.samples_drawn = u64::MAX;
        let mut r = Roadmap::from_parts(parts).unwrap();
        r.next_enhance_round();
        r.add_samples_drawn(5);
        let back = Roadmap::from_bytes(&r.to_bytes(b"", b"")).unwrap();
        assert_eq!(back.info.enhance_rounds, u64::MAX);
        assert_eq!(back.info.samples_drawn, u64::MAX);
    }

    /// A fresh folder for one test.
    fn tempfile_dir(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("prm-io-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn info_reads_the_header_and_small_sections() {
        let r = small();
        let dir = std::env::temp_dir().join(format!("prm-io-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("small.roadmap");
        let size = r.save(&path, b"scene", b"resolution=0.05").unwrap();
        let info = read_info(&path).unwrap();
        assert_eq!(info.file_len, size);
        assert_eq!(info.nodes as usize, r.node_count());
        assert_eq!(info.edges as usize, r.edge_count());
        assert_eq!(info.components as usize, r.component_count());
        assert_eq!(info.options, *r.options());
        assert_eq!(info.scene, b"scene");
        assert_eq!(info.prm_version, env!("CARGO_PKG_VERSION"));
        let loaded = Roadmap::load(&path).unwrap();
        assert_eq!(loaded.info, info);
        // only the roadmap is left in the folder
        let names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Hand-made hierarchies for the tests below (a review found the cases they cover).
    mod doctored {
        use super::*;
        use crate::roadmap::hierarchy::StoredHierarchy;
        use crate::{Heuristic, NodeId, NodeState, RoadmapOptions};
        use rand::{Rng, SeedableRng};

        const EDGE: u32 = u32::MAX;

        /// A star: hub 0 at the origin, nodes 1..=k on the unit circle, an edge hub-leaf each.
        fn star(k: usize) -> Roadmap {
            let mut nodes = vec![0.0, 0.0];
            let mut edges = Vec::new();
            for j in 1..=k {
                let t = j as f64 / k as f64 * 6.0;
                nodes.extend_from_slice(&[t.cos(), t.sin()]);
                // the metric length, bit for bit (the distance from the origin)
                edges.push((
                    0u32,
                    j as u32,
                    (t.cos() * t.cos() + t.sin() * t.sin()).sqrt(),
                ));
            }
            Roadmap::from_parts(RoadmapParts {
                dof: 2,
                options: RoadmapOptions::default(),
                key_group: 1,
                key_len: 2,
                nodes,
                keys: vec![],
                edges,
                samples_drawn: 0,
                enhance_rounds: 0,
                edge_states: vec![],
                node_states: vec![],
                checking: Default::default(),
                rejected_edges: Default::default(),
            })
            .unwrap()
        }

        /// A sound-looking hierarchy of `star(k)` whose arcs double at every level: level
        /// `v` for node `v`; node 0's arcs are its edges, node `i` has arcs to every `j > i`
        /// through node `i - 1`, weights the exact sums. Unpacked in full, the arc from
        /// `k - 1` to `k` is `2^(k-1)` edges long.
        fn doubling(r: &Roadmap, k: usize) -> StoredHierarchy {
            let n = k + 1;
            let mut w = vec![vec![f64::NAN; n]; n];
            for (j, x) in w[0].iter_mut().enumerate().skip(1) {
                *x = r.distance(NodeId(0), NodeId(j as u32));
            }
            for i in 1..k {
                for j in i + 1..=k {
                    w[i][j] = w[i - 1][i] + w[i - 1][j];
                }
            }
            let mut h = StoredHierarchy {
                level: (0..n as u32).collect(),
                start: vec![0],
                to: vec![],
                via: vec![],
                weight: vec![],
                shortcuts: 0,
                core: 0,
            };
            for (i, row) in w.iter().enumerate() {
                for (j, &wij) in row.iter().enumerate().skip(i + 1) {
                    h.to.push(j as u32);
                    h.via.push(if i == 0 { EDGE } else { i as u32 - 1 });
                    h.shortcuts += usize::from(i > 0);
                    h.weight.push(wij);
                }
                h.start.push(h.to.len() as u32);
            }
            h
        }

        /// Exponential unpacking is cut short: the search gives the hierarchy's route up and
        /// runs A*, with Dijkstra's answer.
        #[test]
        fn a_doubling_hierarchy_is_given_up() {
            let k = 24;
            let r = star(k);
            r.install_query_index(&StoredIndex {
                nodes: r.node_count(),
                edges: r.edge_count(),
                decision: Ok(doubling(&r, k)),
            });
            assert!(r.query_index().is_some(), "it passes the checks");
            let loaded = Roadmap::from_bytes(&r.to_bytes(b"", b"")).unwrap().roadmap;
            assert!(loaded.query_index().is_some());
            let (a, b) = (k as u32 - 1, k as u32);
            let (cost, route) = loaded.search(a, b).unwrap();
            let (want, shortest) = loaded.search_with_heuristic(a, b, Heuristic::Zero).unwrap();
            assert_eq!(route, shortest);
            assert_eq!(route.len(), 3);
            assert!((cost - want).abs() <= 1e-12);
        }

        /// Hierarchies this code writes come back from a file whatever the edges: random
        /// states, parallel, zero-weight and self-loop edges, 0 and 1 nodes; and answer like
        /// Dijkstra's algorithm.
        #[test]
        fn written_hierarchies_come_back() {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
            let mut accepted = 0;
            for case in 0..16 {
                let base = crate::roadmap::test_roadmaps::wall(200 + 40 * case, 4 + case % 9);
                let mut parts = base.to_parts();
                parts.edge_states = (0..parts.edges.len())
                    .map(|_| match rng.random_range(0..10) {
                        0 | 1 => EdgeState::Invalid,
                        2 if case % 2 == 0 => EdgeState::Unchecked,
                        _ => EdgeState::Valid,
                    })
                    .collect();
                if case % 3 == 0 {
                    let (a, b, w) = parts.edges[0];
                    parts.edges.push((a, b, w * 2.0));
                    parts.edges.push((b, a, w * 0.5));
                    parts.edges.push((a, a, 0.0));
                    let q: Vec<f64> = parts.nodes[..2].to_vec();
                    parts.nodes.extend_from_slice(&q);
                    let dup = (parts.nodes.len() / 2 - 1) as u32;
                    parts.edges.push((0, dup, 0.0));
                    parts.edge_states.extend([EdgeState::Valid; 4]);
                    if !parts.node_states.is_empty() {
                        parts.node_states.push(NodeState::Valid);
                    }
                }
                let r = Roadmap::from_parts(parts).unwrap();
                if r.hierarchy().is_none() {
                    continue;
                }
                let loaded = Roadmap::from_bytes(&r.to_bytes(b"", b"")).unwrap().roadmap;
                assert_eq!(loaded.query_index(), r.query_index(), "case {case}");
                accepted += 1;
                let n = loaded.node_count() as u32;
                for a in [0, 1, n / 2, n - 1] {
                    for b in (0..n).step_by(7) {
                        let h = loaded.search(a, b).map(|x| x.0);
                        let d = loaded
                            .search_with_heuristic(a, b, Heuristic::Zero)
                            .map(|x| x.0);
                        match (h, d) {
                            (Some(h), Some(d)) => {
                                assert!(
                                    (h - d).abs() <= 1e-9 * d.max(1.0),
                                    "case {case}: {h} vs {d}"
                                )
                            }
                            (None, None) => {}
                            x => panic!("case {case} {a}->{b}: {x:?}"),
                        }
                    }
                }
            }
            assert!(accepted >= 12, "{accepted}");
            for k in [0usize, 1] {
                let mut parts = crate::roadmap::test_roadmaps::wall(10, 3).to_parts();
                parts.nodes.truncate(2 * k);
                parts.edges.clear();
                parts.edge_states.clear();
                parts.node_states.clear();
                let r = Roadmap::from_parts(parts).unwrap();
                assert!(r.hierarchy().is_some());
                let loaded = Roadmap::from_bytes(&r.to_bytes(b"", b"")).unwrap().roadmap;
                assert_eq!(loaded.query_index(), r.query_index(), "{k} nodes");
            }
        }

        /// A file whose edge states were changed after its index was made (an invalid edge
        /// made valid again, checksums and counts made right): the index is refused unless
        /// the freed edge changes no distance, so the answers stay Dijkstra's.
        #[test]
        fn a_stale_index_gives_no_wrong_answer() {
            let base = crate::roadmap::test_roadmaps::wall(600, 8);
            let comps = base.component_count();
            let (mut tried, mut refused) = (0, 0);
            for e in 0..base.edge_count() {
                let mut r = Roadmap::from_parts(base.to_parts()).unwrap();
                if r.edge_state(e) != Some(EdgeState::Valid) {
                    continue;
                }
                r.set_edge_state(e, EdgeState::Invalid);
                r.rebuild_components();
                if r.component_count() != comps {
                    continue;
                }
                assert!(r.hierarchy().is_some());
                let mut b = r.to_bytes(b"", b"");
                let (off, _) = section_at(&b, Kind::EdgeStates);
                assert_eq!(b[off + e], EdgeState::Invalid.to_byte());
                b[off + e] = EdgeState::Valid.to_byte();
                let (so, _) = section_at(&b, Kind::Summary);
                let valid = u64_at(&b, so + 40) + 1;
                let invalid = u64_at(&b, so + 48) - 1;
                b[so + 40..so + 48].copy_from_slice(&valid.to_le_bytes());
                b[so + 48..so + 56].copy_from_slice(&invalid.to_le_bytes());
                reseal(&mut b);
                let loaded = Roadmap::from_bytes(&b).unwrap().roadmap;
                tried += 1;
                if loaded.query_index().is_none() {
                    refused += 1;
                }
                let x = base.raw_edges()[e];
                let (hc, _) = loaded.search(x.a, x.b).unwrap();
                let (dc, _) = loaded
                    .search_with_heuristic(x.a, x.b, Heuristic::Zero)
                    .unwrap();
                assert!(hc <= dc * (1.0 + 1e-9), "edge {e}: {hc} vs {dc}");
                if tried == 60 {
                    break;
                }
            }
            assert_eq!(tried, 60);
            assert!(refused > 30, "{refused} of {tried} refused");
        }
    }
}
