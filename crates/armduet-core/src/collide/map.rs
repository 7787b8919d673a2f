//! The collision map of Section 4.3.3.
//!
//! Robot 1's wrist-sphere centre c1(k) is given at servo instants
//! k = 0..K; robot 2's path is a polyline (one or more straight segments,
//! eq. 4.26 for one). At every k the map holds the traveled-length
//! intervals of robot 2's path within the radius sum R = r1 + r2 of c1(k):
//! per segment the roots of the quadratic eq. (4.29) in lambda, clipped to
//! the segment and mapped to traveled length over the whole polyline;
//! intervals of adjacent segments that meet at a vertex are merged.
//!
//! Eq. (4.29) as transcribed has (p1(k) - p2(k0))^T (p1(k) - p2(k0)) in its
//! linear term; expanding eq. (4.28) gives (p1(k) - p2(k0))^T (p2(kf) - p2(k0)),
//! which is what is solved here (see [`super::distance::line_sphere`]).
//!
//! # Regions
//!
//! The collision set in the (time, length) plane is split into regions, its
//! connected components, with c1 moving on the chord between instants (the
//! model of [`super::swept`]). Within one time step and one segment of robot
//! 2, |c1(t) - p2(s)|^2 is a convex quadratic in (t, s), so its sublevel set
//! is convex: intervals on the same segment at k and k + 1 are always
//! connected, even when fast motion makes them disjoint in length.
//! Intervals on different segments connect across a step when every vertex
//! between them comes within R of the chord c1(k)-c1(k+1). Two instants with
//! an empty instant between them never connect. Each region has a bounding
//! window (k_s, k_e, l_s, l_e) over its instants (the thesis's Fig. 4.9).
//!
//! # Robot 2's trajectory
//!
//! [`CollisionMap::check_curve`] takes robot 2's traveled length at the same
//! servo instants (resample another period with
//! [`super::track::resample_lengths`]) and reports every instant where the
//! curve lies in a collision interval, with the region and the depth.
//! Past the last given instant either robot rests where it ended.

use nalgebra::Vector3;

use super::distance::{line_sphere_raw, point_segment};
pub use super::map_curve::*;
pub(super) use regions::{find, grow_region, union};

mod regions;
use super::polyline::Polyline;
use super::{check_length, check_points, LENGTH_MERGE};
use crate::error::{Error, Result};

/// One collision interval of the map: the traveled lengths [lo, hi] (m) of
/// robot 2's path within the radius sum of robot 1's centre at instant k.
/// lo = hi is a touching point (the double root of eq. 4.29).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapInterval {
    /// Servo instant of robot 1.
    pub k: usize,
    /// Start of the interval (m of traveled length along robot 2's path).
    pub lo: f64,
    /// End of the interval (m).
    pub hi: f64,
    /// Index into [`CollisionMap::regions`].
    pub region: usize,
}

/// A collision region and its bounding window (Fig. 4.9).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Region {
    /// First instant k_s.
    pub k_start: usize,
    /// Last instant k_e.
    pub k_end: usize,
    /// Smallest traveled length l_s (m).
    pub length_start: f64,
    /// Largest traveled length l_e (m).
    pub length_end: f64,
    /// Number of [`MapInterval`]s in the region.
    pub intervals: usize,
}

/// The collision map of robot 1's centres against robot 2's path.
#[derive(Debug, Clone, PartialEq)]
pub struct CollisionMap {
    radius_sum: f64,
    total_length: f64,
    steps: usize,
    intervals: Vec<MapInterval>,
    columns: Vec<usize>,
    regions: Vec<Region>,
}

#[derive(Debug, Clone, Copy)]
pub(super) struct Segment {
    p0: Vector3<f64>,
    p1: Vector3<f64>,
    d: Vector3<f64>,
    a: f64,
    s0: f64,
    s1: f64,
    /// Shorter than [`LENGTH_MERGE`]: tested as the point p0.
    point: bool,
}

impl Segment {
    /// The traveled lengths of this segment within `radius` of `c`.
    #[inline]
    fn piece(&self, c: &Vector3<f64>, radius: f64) -> Option<(f64, f64)> {
        if self.point {
            return ((c - self.p0).norm() <= radius).then_some((self.s0, self.s1));
        }
        // eq. (4.29) on this segment
        let (lo, hi) = line_sphere_raw(&self.p0, &self.p1, &self.d, self.a, c, radius)?;
        if hi < 0.0 || lo > 1.0 {
            return None;
        }
        let len = self.s1 - self.s0;
        let lo = if lo <= 0.0 { self.s0 } else { (self.s0 + lo * len).min(self.s1) };
        let hi = if hi >= 1.0 { self.s1 } else { (self.s0 + hi * len).max(lo) };
        Some((lo, hi))
    }
}

#[derive(Debug, Clone, Copy)]
pub(super) struct Piece {
    seg: usize,
    lo: f64,
    hi: f64,
}

impl CollisionMap {
    /// The map of robot 1's sphere centres `centres` (m, world frame, one per
    /// servo instant k = 0..K) against robot 2's `path`, for the radius sum
    /// `radius_sum` = r1 + r2 (m, > 0).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for no centres, a radius sum that is not
    /// positive, or magnitudes beyond [`super::MAX_COORDINATE`];
    /// [`Error::NonFinite`] for NaN or infinity.
    pub fn new(centres: &[Vector3<f64>], path: &Polyline, radius_sum: f64) -> Result<Self> {
        if centres.is_empty() {
            return Err(Error::InvalidParameter {
                name: "centres".into(),
                detail: "is empty; the map needs robot 1's centre at one instant at least".into(),
            });
        }
        check_points("centres", centres)?;
        check_length("radius_sum", radius_sum, true, "m")?;
        let verts = path.vertices();
        let cum = path.cumulative_lengths();
        let segments: Vec<Segment> = if verts.len() == 1 {
            vec![Segment { p0: verts[0], p1: verts[0], d: Vector3::zeros(), a: 0.0, s0: 0.0, s1: 0.0, point: true }]
        } else {
            (0..verts.len() - 1)
                .map(|j| {
                    let d = verts[j + 1] - verts[j];
                    Segment {
                        p0: verts[j],
                        p1: verts[j + 1],
                        d,
                        a: d.norm_squared(),
                        s0: cum[j],
                        s1: cum[j + 1],
                        point: cum[j + 1] - cum[j] < LENGTH_MERGE,
                    }
                })
                .collect()
        };

        let steps = centres.len();
        let mut pieces: Vec<Piece> = Vec::new();
        let mut piece_cols = Vec::with_capacity(steps + 1);
        for c in centres {
            piece_cols.push(pieces.len());
            for (j, seg) in segments.iter().enumerate() {
                if let Some((lo, hi)) = seg.piece(c, radius_sum) {
                    pieces.push(Piece { seg: j, lo, hi });
                }
            }
        }
        piece_cols.push(pieces.len());

        let mut parent: Vec<usize> = (0..pieces.len()).collect();
        // Intervals at one instant: pieces of adjacent segments meeting at a vertex.
        let mut spans: Vec<(usize, usize, usize)> = Vec::new(); // (k, first piece, end piece)
        for k in 0..steps {
            let (b, e) = (piece_cols[k], piece_cols[k + 1]);
            let mut first = b;
            for p in b + 1..e {
                if pieces[p].lo - pieces[p - 1].hi <= LENGTH_MERGE {
                    union(&mut parent, p - 1, p);
                } else {
                    spans.push((k, first, p));
                    first = p;
                }
            }
            if b < e {
                spans.push((k, first, e));
            }
        }
        // Across a step: see the module documentation.
        let mut linked: Vec<Option<bool>> = vec![None; segments.len()];
        let mut order: Vec<usize> = Vec::new();
        for k in 0..steps.saturating_sub(1) {
            let (b0, e0, e1) = (piece_cols[k], piece_cols[k + 1], piece_cols[k + 2]);
            if b0 == e0 || e0 == e1 {
                continue;
            }
            order.clear();
            order.extend(b0..e1);
            order.sort_by_key(|&p| (pieces[p].seg, p));
            linked.iter_mut().for_each(|l| *l = None);
            let (c0, c1) = (&centres[k], &centres[k + 1]);
            for w in order.windows(2) {
                let (p, q) = (w[0], w[1]);
                let (sp, sq) = (pieces[p].seg, pieces[q].seg);
                let connected = (sp + 1..=sq)
                    .all(|m| *linked[m].get_or_insert_with(|| point_segment(&verts[m], c0, c1).0 <= radius_sum));
                if connected {
                    union(&mut parent, p, q);
                }
            }
        }

        let mut region_of_root = vec![usize::MAX; pieces.len()];
        let mut regions: Vec<Region> = Vec::new();
        let mut intervals = Vec::with_capacity(spans.len());
        let mut columns = Vec::with_capacity(steps + 1);
        let mut next_span = 0;
        for k in 0..steps {
            columns.push(intervals.len());
            while next_span < spans.len() && spans[next_span].0 == k {
                let (_, first, end) = spans[next_span];
                let root = find(&mut parent, first);
                let (lo, hi) = (pieces[first].lo, pieces[first..end].iter().fold(pieces[first].hi, |m, p| m.max(p.hi)));
                let region = grow_region(&mut regions, &mut region_of_root[root], k, lo, hi);
                intervals.push(MapInterval { k, lo, hi, region });
                next_span += 1;
            }
        }
        columns.push(intervals.len());
        Ok(Self { radius_sum, total_length: path.length(), steps, intervals, columns, regions })
    }

    /// A map from collision intervals given per servo instant: `columns[k]`
    /// holds instant k's intervals [lo, hi] of traveled length (m) along a
    /// path of `total_length` (m); `radius_sum` is what
    /// [`CollisionMap::radius_sum`] reports (for the whole-arm map of
    /// [`super::arm_map`], the clearance it was built for). Within a column
    /// intervals are sorted and those closer than [`LENGTH_MERGE`] merged.
    /// Regions are the classes of intervals connected through instants:
    /// intervals at k and k + 1 that overlap (closed, within
    /// [`LENGTH_MERGE`]) are one region. When each column covers all the
    /// collisions of its own time cell, a connected collision set crosses
    /// the boundary between two cells at some time, and its points there lie
    /// in an interval of both columns, which therefore overlap: so a region
    /// is a union of whole connected components, never part of one.
    pub(crate) fn from_columns(columns: Vec<Vec<(f64, f64)>>, total_length: f64, radius_sum: f64) -> Self {
        let steps = columns.len().max(1);
        let mut merged: Vec<Vec<(f64, f64)>> = Vec::with_capacity(steps);
        for mut col in columns {
            col.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.total_cmp(&y.1)));
            let mut out: Vec<(f64, f64)> = Vec::with_capacity(col.len());
            for (lo, hi) in col {
                match out.last_mut() {
                    Some(last) if lo - last.1 <= LENGTH_MERGE => last.1 = last.1.max(hi),
                    _ => out.push((lo, hi)),
                }
            }
            merged.push(out);
        }
        merged.resize(steps, Vec::new());
        let mut offsets = Vec::with_capacity(steps + 1);
        let mut flat: Vec<(f64, f64)> = Vec::new();
        for col in &merged {
            offsets.push(flat.len());
            flat.extend_from_slice(col);
        }
        offsets.push(flat.len());
        let mut parent: Vec<usize> = (0..flat.len()).collect();
        for k in 0..steps.saturating_sub(1) {
            let (b0, e0, e1) = (offsets[k], offsets[k + 1], offsets[k + 2]);
            // Both columns are sorted and disjoint: a two-pointer sweep finds
            // every overlapping pair.
            let (mut p, mut q) = (b0, e0);
            while p < e0 && q < e1 {
                let (x, y) = (flat[p], flat[q]);
                if x.0 <= y.1 + LENGTH_MERGE && y.0 <= x.1 + LENGTH_MERGE {
                    union(&mut parent, p, q);
                }
                if x.1 < y.1 {
                    p += 1;
                } else {
                    q += 1;
                }
            }
        }
        let mut region_of_root = vec![usize::MAX; flat.len()];
        let mut regions: Vec<Region> = Vec::new();
        let mut intervals = Vec::with_capacity(flat.len());
        let mut columns_out = Vec::with_capacity(steps + 1);
        for k in 0..steps {
            columns_out.push(intervals.len());
            for (p, &(lo, hi)) in flat.iter().enumerate().take(offsets[k + 1]).skip(offsets[k]) {
                let root = find(&mut parent, p);
                let region = grow_region(&mut regions, &mut region_of_root[root], k, lo, hi);
                intervals.push(MapInterval { k, lo, hi, region });
            }
        }
        columns_out.push(intervals.len());
        Self { radius_sum, total_length, steps, intervals, columns: columns_out, regions }
    }

    /// r1 + r2 (m).
    pub fn radius_sum(&self) -> f64 {
        self.radius_sum
    }

    /// Length l_f of robot 2's path (m).
    pub fn total_length(&self) -> f64 {
        self.total_length
    }

    /// Number of servo instants K + 1.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Every interval, ordered by k and then by length.
    pub fn intervals(&self) -> &[MapInterval] {
        &self.intervals
    }

    /// The intervals at instant k, ordered by length; past the last instant
    /// robot 1 rests, so the last instant's intervals are returned.
    pub fn intervals_at(&self, k: usize) -> &[MapInterval] {
        let k = k.min(self.steps - 1);
        &self.intervals[self.columns[k]..self.columns[k + 1]]
    }

    /// The regions, ordered by first instant and then by length.
    pub fn regions(&self) -> &[Region] {
        &self.regions
    }

    /// The interval containing traveled length `s` (m) at instant `k`, if any.
    pub fn interval_containing(&self, k: usize, s: f64) -> Option<&MapInterval> {
        self.intervals_at(k).iter().find(|iv| iv.lo <= s && s <= iv.hi)
    }

    /// Robot 2's traveled-length curve `lengths` (m, one per servo instant on
    /// robot 1's grid) against the map: every instant where it lies in a
    /// collision interval (closed), with region and depth. The check runs to
    /// the later of both ends, each robot resting at its last value.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for no lengths, [`Error::NonFinite`] for
    /// NaN or infinity.
    pub fn check_curve(&self, lengths: &[f64]) -> Result<CurveCheck> {
        if lengths.is_empty() {
            return Err(Error::InvalidParameter {
                name: "lengths".into(),
                detail: "is empty; robot 2's traveled length at one instant at least is required".into(),
            });
        }
        crate::error::ensure_finite("lengths", lengths)?;
        let n = self.steps.max(lengths.len());
        let mut contacts = Vec::new();
        for k in 0..n {
            let s = lengths[k.min(lengths.len() - 1)];
            if let Some(iv) = self.interval_containing(k, s) {
                contacts.push(Contact { k, length: s, region: iv.region, depth: (s - iv.lo).min(iv.hi - s) });
            }
        }
        Ok(CurveCheck { contacts })
    }
}
