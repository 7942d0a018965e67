//! The obstacle field the control law sums over: the `q` ellipses of a
//! scenario, inflated and precomputed as quadratic forms, stored as
//! structure-of-arrays in groups of `LANES`, scanned with the widest SIMD
//! kernel the CPU has (or through a [`ZoneGrid`] for large fields), and the
//! index plumbing between an obstacle `l` and its group and lane.
//!
//! The law's equations themselves live in [`super::law`]; this file only
//! decides which obstacles contribute a term at a point, in which order
//! (increasing `l`, so every path gives the same sum to the last bit), and
//! what the solver needs besides (`min R_l`, the zone fingerprint, probes).

use std::cell::Cell;

use super::grid::{Aabb, ZoneForm, ZoneGrid};
use super::laws::paper as law;
use super::shape::{EllipseShape, QuadraticForm};
use crate::model::{Obstacle, Turn, Vec2};

/// Obstacles are processed in fixed groups of this many, so that the
/// sensing-zone test of one group compiles to vector instructions.
const LANES: usize = 8;

type Lane = [f64; LANES];

/// One group's centres and sensing-zone forms side by side: all the scan
/// reads at every evaluation, in one place.
#[derive(Debug, Clone, Copy)]
struct ZoneGroup {
    center_x: Lane,
    center_y: Lane,
    xx: Lane,
    xy: Lane,
    yy: Lane,
}

impl ZoneGroup {
    /// A group of padding lanes, whose zones hold no point: the unit circle
    /// about [`FAR_AWAY`].
    const PADDING: ZoneGroup = ZoneGroup {
        center_x: [FAR_AWAY; LANES],
        center_y: [FAR_AWAY; LANES],
        xx: [1.0; LANES],
        xy: [0.0; LANES],
        yy: [1.0; LANES],
    };
}

/// Where padding lanes put their (non-existent) obstacle: far enough that no
/// robot position comes within a sensing zone, small enough that squaring the
/// offset stays finite.
const FAR_AWAY: f64 = 1e150;

/// The `q` ellipses of a scenario, inflated and precomputed for fast
/// evaluation, stored as structure-of-arrays in groups of `LANES`.
///
/// For each obstacle both ellipses (the inflated body and its sensing zone)
/// are stored as the quadratic form `Q(d) = xx·dx² + xy·dx·dy + yy·dy²` of the
/// offset `d = x − o_l`, which is the paper's `(dx/a)² + (dy/b)²` after the
/// rotation into the ellipse's frame. For an axis-aligned ellipse `xy = 0` and
/// the form is bit for bit the paper's expression with reciprocals.
#[derive(Debug, Clone)]
pub struct ObstacleField {
    len: usize,
    kernel: Kernel,
    /// Each obstacle as the laws see it, for the laws other than the
    /// paper's and for Euclidean gaps.
    shapes: Vec<EllipseShape>,
    zones: Vec<ZoneGroup>,
    body_xx: Vec<Lane>,
    body_xy: Vec<Lane>,
    body_yy: Vec<Lane>,
    /// Which obstacles' zones may contain a point, for fields large enough
    /// that looking up beats scanning; `None` means the plain scan.
    index: Option<ZoneGrid>,
    /// How `β_l` is chosen; `None` for laws that do not turn (every `β_l`
    /// is then +1 and never switches).
    turn: Option<Turn>,
    /// The free-space skip; `None` when some zone cannot be boxed.
    free_space: Option<FreeSpace>,
}

/// The free-space skip: a disk remembered from the last step end found
/// outside every sensing zone, inside which no zone test can pass, so
/// evaluations there skip the scan (and return the empty sum, exactly what
/// the scan would give). A trajectory moves a tiny distance per step, so in
/// free space one disk serves thousands of evaluations.
///
/// Why it is exact: every point where the engine evaluates `D_l < 1` lies
/// in zone `l`'s padded box ([`Aabb::of_zone`], the spatial index's own
/// guarantee), and the disk's radius is below the distance from its centre
/// to every box, so no point of the disk is in any box. The field is
/// static, so a disk stays exact for the whole run.
#[derive(Debug, Clone)]
struct FreeSpace {
    /// Each zone's padded box, in obstacle order.
    boxes: Vec<Aabb>,
    /// The disk remembered; a run's system is its own, so the cell is never
    /// shared between threads.
    disk: Cell<FreeDisk>,
}

/// The open disk `‖p − center‖² < radius_squared`.
#[derive(Debug, Clone, Copy)]
struct FreeDisk {
    center: Vec2,
    radius_squared: f64,
}

/// The radius of a free disk is its centre's distance to the nearest box
/// shrunk by this factor, far more than the few ulps by which computing
/// that distance and the disk test can round.
const FREE_DISK_SHRINK: f64 = 1.0 - 1e-9;

impl FreeSpace {
    /// The memo for zones `forms`, or `None` when some zone has no reliable
    /// box.
    fn new(forms: &[ZoneForm]) -> Option<FreeSpace> {
        let boxes = forms
            .iter()
            .map(Aabb::of_zone)
            .collect::<Option<Vec<_>>>()?;
        Some(FreeSpace {
            boxes,
            disk: Cell::new(FreeDisk {
                center: Vec2::zeros(),
                radius_squared: 0.0,
            }),
        })
    }

    /// Whether `p` is in the remembered disk (never for a non-finite `p`).
    #[inline(always)]
    fn holds(&self, p: Vec2) -> bool {
        let disk = self.disk.get();
        (p - disk.center).norm_squared() < disk.radius_squared
    }

    /// Remembers the largest disk about `p` that stays clear of every box:
    /// of all of them, or, through `index`, of those within a cell's edge of
    /// `p` (the disk then reaches no farther than that edge).
    #[cold]
    #[inline(never)]
    fn remember_around(&self, p: Vec2, index: Option<&ZoneGrid>) {
        let distance_squared = |b: &Aabb| {
            let dx = (b.min.x - p.x).max(p.x - b.max.x).max(0.0);
            let dy = (b.min.y - p.y).max(p.y - b.max.y).max(0.0);
            dx * dx + dy * dy
        };
        let nearest = match index {
            None => self
                .boxes
                .iter()
                .map(distance_squared)
                .fold(f64::INFINITY, f64::min),
            Some(index) => {
                let reach = Vec2::repeat(index.cell_edge());
                // Padded, so that it holds every point of the disk however
                // `p ± reach` and the disk test round.
                let Some(square) = Aabb::padded(p - reach, p + reach) else {
                    return;
                };
                let mut nearest = reach.x * reach.x;
                index.for_each_overlapping(&square, |l| {
                    nearest = nearest.min(distance_squared(&self.boxes[l]));
                });
                nearest
            }
        };
        self.disk.set(FreeDisk {
            center: p,
            radius_squared: nearest * FREE_DISK_SHRINK,
        });
    }
}

/// Fields with at least this many obstacles get a [`ZoneGrid`]. Below it the
/// vectorised scan of every obstacle is as fast (measured, see
/// `docs/performance.md`).
pub(super) const INDEX_MIN_OBSTACLES: usize = 32;

/// What the control law needs from the obstacles at one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldSum {
    /// `S = Σ α_l β_l / R_l` over the obstacles whose sensing zone contains
    /// the point, summed in increasing obstacle index.
    pub sum: f64,
    /// The first obstacle (lowest index) with `R_l ≤ 0`: the point is inside
    /// it and the law is undefined there.
    pub inside: Option<usize>,
    /// Only filled by [`ObstacleField::accumulate_full`]:
    pub detail: ZoneDetail,
}

/// Which instruction set evaluates the sensing-zone tests. Every kernel
/// runs the same Rust code with the same operations in the same order (no
/// fused multiply-add is formed), so they agree to the last bit; the wider
/// ones only do more lanes per instruction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kernel {
    Portable,
    #[cfg(target_arch = "x86_64")]
    Avx2,
    #[cfg(target_arch = "x86_64")]
    Avx512,
}

impl Kernel {
    fn detect() -> Kernel {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                return Kernel::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                return Kernel::Avx2;
            }
        }
        Kernel::Portable
    }
}

/// Per-point information the solver uses for events and clearance; computed
/// once per step, not at every stage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZoneDetail {
    /// The smallest `R_l` among obstacles whose sensing zone contains the
    /// point (`+∞` when there is none), and which obstacle it is.
    pub min_r: f64,
    pub nearest: Option<usize>,
    /// A fingerprint of the set of sensing zones containing the point, and of
    /// the sign of `β_l` in each: when either changes between two steps, the
    /// solver scans the obstacles to find and locate the events.
    pub zones: ZoneKey,
}

/// Order-independent fingerprint of (obstacle, β) pairs, see [`ZoneDetail`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ZoneKey {
    pub members: u64,
    pub turning_right: u64,
}

impl ZoneKey {
    /// Adds obstacle `id` with indicator `beta` to the fingerprint.
    pub fn insert(&mut self, id: u64, beta: f64) {
        let h = mix(id);
        self.members = self.members.wrapping_add(h);
        if beta < 0.0 {
            self.turning_right = self.turning_right.wrapping_add(h);
        }
    }
}

/// A 64-bit mixer (splitmix64's finaliser), so that distinct sets of small
/// indices give distinct sums with overwhelming probability.
fn mix(id: u64) -> u64 {
    let mut z = id.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl FieldSum {
    /// The sum over no obstacles.
    const EMPTY: FieldSum = FieldSum {
        sum: 0.0,
        inside: None,
        detail: ZoneDetail {
            min_r: f64::INFINITY,
            nearest: None,
            zones: ZoneKey {
                members: 0,
                turning_right: 0,
            },
        },
    };
}

impl Default for ZoneDetail {
    fn default() -> Self {
        ZoneDetail {
            min_r: f64::INFINITY,
            nearest: None,
            zones: ZoneKey::default(),
        }
    }
}

/// The three quantities of one obstacle at one point, for event location.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Probe {
    /// `D_l − 1`: negative inside the sensing zone.
    pub zone: f64,
    /// `f_l`: `β_l = +1` when `f_l ≤ 0`.
    pub side: f64,
    /// `R_l`: non-positive inside the obstacle.
    pub body: f64,
}

impl ObstacleField {
    /// Precomputes the field of `obstacles` for a robot of radius
    /// `robot_radius`, with `d_max` as the sensing margin unless an obstacle
    /// overrides it.
    pub fn new(obstacles: &[Obstacle], robot_radius: f64, d_max: f64) -> Self {
        let groups = obstacles.len().div_ceil(LANES);
        let mut field = ObstacleField {
            len: obstacles.len(),
            kernel: Kernel::detect(),
            shapes: Vec::with_capacity(obstacles.len()),
            zones: vec![ZoneGroup::PADDING; groups],
            body_xx: vec![[1.0; LANES]; groups],
            body_xy: vec![[0.0; LANES]; groups],
            body_yy: vec![[1.0; LANES]; groups],
            index: None,
            turn: Some(Turn::Centre),
            free_space: None,
        };
        for (l, obstacle) in obstacles.iter().enumerate() {
            let (g, j) = (l / LANES, l % LANES);
            let shape = EllipseShape::new(obstacle, robot_radius, d_max);
            let (a, b) = (shape.semi_axes.x, shape.semi_axes.y);
            let body = shape.body;
            let zone = QuadraticForm::ellipse(a + shape.d_max, b + shape.d_max, obstacle.angle);
            field.zones[g].center_x[j] = obstacle.center.x;
            field.zones[g].center_y[j] = obstacle.center.y;
            field.zones[g].xx[j] = zone.xx;
            field.zones[g].xy[j] = zone.xy;
            field.zones[g].yy[j] = zone.yy;
            field.body_xx[g][j] = body.xx;
            field.body_xy[g][j] = body.xy;
            field.body_yy[g][j] = body.yy;
            field.shapes.push(shape);
        }
        let forms = field.zone_forms();
        if field.len >= INDEX_MIN_OBSTACLES {
            field.index = Some(ZoneGrid::new(&forms));
        }
        field.free_space = FreeSpace::new(&forms);
        field
    }

    /// The same field choosing `β_l` by `turn` (`None`: no turning at all).
    pub fn with_turn(mut self, turn: Option<Turn>) -> Self {
        self.turn = turn;
        self
    }

    /// The same field without its spatial index, and without the
    /// free-space skip that went through it: every evaluation scans all
    /// obstacles. The reference the index is tested against.
    pub fn without_index(mut self) -> Self {
        if self.index.take().is_some() {
            self.free_space = None;
        }
        self
    }

    /// The same field without the free-space skip: every evaluation scans.
    /// The reference the skip is tested against.
    pub fn without_free_space_skip(mut self) -> Self {
        self.free_space = None;
        self
    }

    fn zone_forms(&self) -> Vec<ZoneForm> {
        (0..self.len)
            .map(|l| {
                let (g, j) = (l / LANES, l % LANES);
                ZoneForm {
                    center: Vec2::new(self.zones[g].center_x[j], self.zones[g].center_y[j]),
                    xx: self.zones[g].xx[j],
                    xy: self.zones[g].xy[j],
                    yy: self.zones[g].yy[j],
                }
            })
            .collect()
    }

    /// Visits, ascending and without repeats, every obstacle whose sensing
    /// zone may contain `p` or `q`: all obstacles whose zone status or `β`
    /// can differ between the two points (outside both zones an obstacle has
    /// no events). Without an index, that is every obstacle.
    pub fn for_each_near_either(&self, p: Vec2, q: Vec2, visit: impl FnMut(usize)) {
        match &self.index {
            Some(index) => index.for_each_near_either(p, q, visit),
            None => (0..self.len).for_each(visit),
        }
    }

    /// The number of obstacles `q`.
    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// `S` at `p` for target `e`, and whether `p` is inside an obstacle: what
    /// an integrator stage needs.
    #[inline(always)]
    pub fn accumulate(&self, p: Vec2, e: Vec2) -> FieldSum {
        self.sum_over_zones::<false>(p, e)
    }

    /// As [`accumulate`](Self::accumulate), plus the [`ZoneDetail`] the
    /// solver needs once per step.
    #[inline(always)]
    pub fn accumulate_full(&self, p: Vec2, e: Vec2) -> FieldSum {
        self.sum_over_zones::<true>(p, e)
    }

    /// Inside the free-space skip's disk neither the scan nor the index
    /// runs; a step end (`FULL`) that either finds in free space starts a
    /// new disk.
    #[inline(always)]
    fn sum_over_zones<const FULL: bool>(&self, p: Vec2, e: Vec2) -> FieldSum {
        if self.in_free_space(p) {
            return FieldSum::EMPTY;
        }
        match &self.index {
            Some(index) => self.sum_over_candidates::<FULL>(index, p, e),
            None => self.sum_over_all::<FULL>(p, e),
        }
    }

    /// Whether `p` is in the free-space skip's disk, where no sensing zone
    /// holds it and the sum is empty (`false` without the skip).
    #[inline(always)]
    pub fn in_free_space(&self, p: Vec2) -> bool {
        self.free_space.as_ref().is_some_and(|free| free.holds(p))
    }

    /// The same field evaluated with the portable kernel only, whatever the
    /// CPU offers (the results are identical: see `Kernel`).
    pub fn with_portable_kernel(mut self) -> Self {
        self.kernel = Kernel::Portable;
        self
    }

    /// The first group from `from` on with an obstacle whose sensing zone
    /// contains `p`, found by the widest kernel the CPU has.
    #[inline(always)]
    fn next_group_in_zone(&self, from: usize, p: Vec2) -> Option<usize> {
        let group = match self.kernel {
            Kernel::Portable => self.scan_zones_portable(from, p),
            // SAFETY: `Kernel::detect` chose these only where the CPU has
            // the features.
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2 => unsafe { self.scan_zones_avx2(from, p) },
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512 => unsafe { self.scan_zones_avx512(from, p) },
        };
        (group < self.zones.len()).then_some(group)
    }

    /// [`Self::scan_zones`] for any CPU, kept out of line like the others.
    #[inline(never)]
    fn scan_zones_portable(&self, from: usize, p: Vec2) -> usize {
        self.scan_zones(from, p)
    }

    /// [`Self::scan_zones`] compiled for AVX2 (four lanes per instruction).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn scan_zones_avx2(&self, from: usize, p: Vec2) -> usize {
        self.scan_zones(from, p)
    }

    /// [`Self::scan_zones`] compiled for AVX-512 (a whole group per instruction).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    fn scan_zones_avx512(&self, from: usize, p: Vec2) -> usize {
        self.scan_zones(from, p)
    }

    /// The first group from `from` on whose sensing-zone test holds in some
    /// lane, or the number of groups: every group's `D_l` computed
    /// branch-free, with the operations of [`Self::zone_value`]. A leaf with
    /// a plain integer result, so that calling it costs next to nothing.
    #[inline(always)]
    fn scan_zones(&self, from: usize, p: Vec2) -> usize {
        for (g, group) in self.zones.iter().enumerate().skip(from) {
            let mut zone = [0.0; LANES];
            for (j, d) in zone.iter_mut().enumerate() {
                let dx = p.x - group.center_x[j];
                let dy = p.y - group.center_y[j];
                *d = group.xx[j] * (dx * dx) + group.xy[j] * (dx * dy) + group.yy[j] * (dy * dy);
            }
            if zone.iter().fold(false, |any, &d| any | (d < 1.0)) {
                return g;
            }
        }
        self.zones.len()
    }

    /// The sum over the index's candidates at `p`: they include every
    /// obstacle with `D_l < 1` there and come in increasing index, so the
    /// same terms are added in the same order as by [`Self::sum_over_all`],
    /// and the result is the same to the last bit.
    #[inline(never)]
    fn sum_over_candidates<const FULL: bool>(
        &self,
        index: &ZoneGrid,
        p: Vec2,
        e: Vec2,
    ) -> FieldSum {
        let mut acc = FieldSum::EMPTY;
        for l in index.candidates(p) {
            let (g, j) = (l / LANES, l % LANES);
            let d = self.zone_value(g, j, p);
            if d < 1.0 {
                self.add_term::<FULL>(&mut acc, g, j, d, p, e);
            }
        }
        if FULL && acc.detail.nearest.is_none() {
            self.remember_free_disk(p);
        }
        acc
    }

    /// Starts a new free-space disk about `p`, if the skip is on.
    #[inline(always)]
    fn remember_free_disk(&self, p: Vec2) {
        if let Some(free) = &self.free_space {
            free.remember_around(p, self.index.as_ref());
        }
    }

    /// The plain sum over all obstacles: the vectorised scan finds the
    /// groups holding an obstacle whose zone contains `p`; outside every zone
    /// (nearly every evaluation) that is all, and the sum is empty.
    #[inline(always)]
    fn sum_over_all<const FULL: bool>(&self, p: Vec2, e: Vec2) -> FieldSum {
        match self.next_group_in_zone(0, p) {
            None => {
                if FULL {
                    self.remember_free_disk(p);
                }
                FieldSum::EMPTY
            }
            Some(first) => self.sum_over_groups_from::<FULL>(first, p, e),
        }
    }

    /// The sum over the groups from `first` on (the first one holding an
    /// obstacle whose zone contains `p`): only the in-zone lanes take the
    /// scalar path of [`Self::add_term`], in increasing index. Any faster
    /// variant (a spatial index) must visit the in-zone obstacles in
    /// increasing index so the floating-point sum is the same. Out of line,
    /// so the free-space path of [`Self::sum_over_all`] stays small enough
    /// to inline and keeps its result in registers.
    #[cold]
    #[inline(never)]
    fn sum_over_groups_from<const FULL: bool>(&self, first: usize, p: Vec2, e: Vec2) -> FieldSum {
        let mut acc = FieldSum::EMPTY;
        let mut group = Some(first);
        while let Some(g) = group {
            for j in 0..LANES {
                let d = self.zone_value(g, j, p);
                if d < 1.0 {
                    self.add_term::<FULL>(&mut acc, g, j, d, p, e);
                }
            }
            group = self.next_group_in_zone(g + 1, p);
        }
        acc
    }

    /// Adds `α_l β_l / R_l` of obstacle `(g, j)`, whose sensing-zone value
    /// is `d = D_l < 1`.
    #[cold]
    fn add_term<const FULL: bool>(
        &self,
        acc: &mut FieldSum,
        g: usize,
        j: usize,
        d: f64,
        p: Vec2,
        e: Vec2,
    ) {
        let l = g * LANES + j;
        let offset = Vec2::new(
            p.x - self.zones[g].center_x[j],
            p.y - self.zones[g].center_y[j],
        );
        let r = self.body_value(g, j, offset);
        if r <= 0.0 && acc.inside.is_none() {
            acc.inside = Some(l);
        }
        let b = law::beta(self.side(g, j, offset, e - p));
        acc.sum += law::avoidance_term(d, b, r);
        if FULL {
            if r < acc.detail.min_r {
                acc.detail.min_r = r;
                acc.detail.nearest = Some(l);
            }
            acc.detail.zones.insert(l as u64, b);
        }
    }

    /// `D_l` of obstacle `(g, j)` at `p`, with the very operations of the
    /// vectorised scan in [`Self::sum_over_all`], so both agree to the bit.
    #[inline]
    fn zone_value(&self, g: usize, j: usize, p: Vec2) -> f64 {
        let dx = p.x - self.zones[g].center_x[j];
        let dy = p.y - self.zones[g].center_y[j];
        self.zones[g].xx[j] * (dx * dx)
            + self.zones[g].xy[j] * (dx * dy)
            + self.zones[g].yy[j] * (dy * dy)
    }

    /// `R_l` for offset `d = x − o_l` of obstacle `(g, j)`.
    fn body_value(&self, g: usize, j: usize, d: Vec2) -> f64 {
        self.body_xx[g][j] * (d.x * d.x)
            + self.body_xy[g][j] * (d.x * d.y)
            + self.body_yy[g][j] * (d.y * d.y)
            - 1.0
    }

    /// The quantity whose sign gives `β_l` at offset `d = x − o_l` from
    /// obstacle `(g, j)` with goal offset `goal = e − x`: the paper's `f_l`,
    /// or `g_l = ∇R_l × (e − x)` for `turn = "gradient"`.
    #[inline]
    fn side(&self, g: usize, j: usize, d: Vec2, goal: Vec2) -> f64 {
        match self.turn {
            Some(Turn::Centre) => law::side(d, goal),
            Some(Turn::Gradient) => law::side(self.body_form(g, j).gradient(d), goal),
            None => 0.0,
        }
    }

    fn body_form(&self, g: usize, j: usize) -> QuadraticForm {
        QuadraticForm {
            xx: self.body_xx[g][j],
            xy: self.body_xy[g][j],
            yy: self.body_yy[g][j],
        }
    }

    /// `D_l − 1`, `f_l` (or the turn rule's `g_l`) and `R_l` of obstacle `l` at `p`.
    pub fn probe(&self, l: usize, p: Vec2, e: Vec2) -> Probe {
        let (g, j) = (l / LANES, l % LANES);
        let d = Vec2::new(
            p.x - self.zones[g].center_x[j],
            p.y - self.zones[g].center_y[j],
        );
        Probe {
            zone: self.zone_value(g, j, p) - 1.0,
            side: self.side(g, j, d, e - p),
            body: self.body_value(g, j, d),
        }
    }
}

impl ObstacleField {
    /// The Euclidean distance from `p` to the inflated obstacle `l`
    /// (0 inside it).
    pub fn gap(&self, l: usize, p: Vec2) -> Option<f64> {
        Some(self.shapes.get(l)?.nearest(p).distance)
    }

    /// Every obstacle, inflated, in source order.
    pub fn shapes(&self) -> &[EllipseShape] {
        &self.shapes
    }
}
