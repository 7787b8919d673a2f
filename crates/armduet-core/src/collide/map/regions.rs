//! The map's regions: the connected components of its intervals (a
//! union-find over the intervals of consecutive servo instants that
//! overlap), each grown to the box of servo instants and traveled lengths
//! it covers.

use super::Region;

/// The root of `x`'s component; every index on the way is pointed at it.
pub(in crate::collide) fn find(parent: &mut [usize], mut x: usize) -> usize {
    let mut root = x;
    while parent[root] != root {
        root = parent[root];
    }
    while parent[x] != root {
        let next = parent[x];
        parent[x] = root;
        x = next;
    }
    root
}

/// Joins the components of `a` and `b`.
pub(in crate::collide) fn union(parent: &mut [usize], a: usize, b: usize) {
    let (ra, rb) = (find(parent, a), find(parent, b));
    // The smaller index becomes the root, so the result does not depend on order.
    if ra < rb {
        parent[rb] = ra;
    } else if rb < ra {
        parent[ra] = rb;
    }
}

/// Adds the interval [lo, hi] at servo instant k to the region of its
/// connected component (`slot`: the component's region index, usize::MAX
/// until its first interval opens one), and returns the region's index.
pub(in crate::collide) fn grow_region(
    regions: &mut Vec<Region>,
    slot: &mut usize,
    k: usize,
    lo: f64,
    hi: f64,
) -> usize {
    if *slot == usize::MAX {
        *slot = regions.len();
        regions.push(Region { k_start: k, k_end: k, length_start: lo, length_end: hi, intervals: 0 });
    }
    let r = &mut regions[*slot];
    r.k_end = k;
    r.length_start = r.length_start.min(lo);
    r.length_end = r.length_end.max(hi);
    r.intervals += 1;
    *slot
}
