//! Where a traveled-length curve meets a collision map's regions: the contacts and the check's verdict.

/// An instant where robot 2's traveled-length curve lies in a collision interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Servo instant.
    pub k: usize,
    /// Robot 2's traveled length there (m).
    pub length: f64,
    /// Index into [`CollisionMap::regions`](super::CollisionMap::regions).
    pub region: usize,
    /// Distance (m of length) from the nearer end of the interval; 0 when
    /// the curve only touches the region's boundary.
    pub depth: f64,
}

/// Every contact of a traveled-length curve with the map, in order of k.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CurveCheck {
    /// The contacts.
    pub contacts: Vec<Contact>,
}

impl CurveCheck {
    /// True if the curve never touches a region.
    pub fn is_clear(&self) -> bool {
        self.contacts.is_empty()
    }

    /// The first contact (k and length).
    pub fn first(&self) -> Option<&Contact> {
        self.contacts.first()
    }

    /// True if the curve enters a region (depth > 0), not only touches it.
    pub fn enters(&self) -> bool {
        self.contacts.iter().any(|c| c.depth > 0.0)
    }

    /// The regions touched, ascending, each once.
    pub fn regions(&self) -> Vec<usize> {
        let mut r: Vec<usize> = self.contacts.iter().map(|c| c.region).collect();
        r.sort_unstable();
        r.dedup();
        r
    }
}
