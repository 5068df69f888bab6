//! Staged raw frames into core objects in the ego frame, and the choice of the objects a
//! snapshot keeps when the radar reports more than the core holds.

use super::config::{ClassSizes, Transform, RADAR_MAX_OBJECTS};
use super::cycle::Staged;
use crate::wire::{obj_extended, obj_general, obj_quality};
use edrf_core::{Object, ObjectClass, Vec2, MAX_OBJECTS};

/// One staged object as a core object.
pub(crate) fn to_object(s: &Staged, tf: &Transform, sizes: &ClassSizes) -> Object {
    let g = obj_general::Repr::parse(&obj_general::Packet::new_unchecked(&s.general[..]));
    let q = s
        .quality
        .map(|q| obj_quality::Repr::parse(&obj_quality::Packet::new_unchecked(&q[..])));
    let e = s
        .extended
        .map(|e| obj_extended::Repr::parse(&obj_extended::Packet::new_unchecked(&e[..])));
    let class = e.map_or(ObjectClass::Unknown, |e| e.class.to_core());
    let default = sizes.of(class);
    // A zero length or width is the radar saying "not measured", not a zero-size object.
    let (length, width) = match e {
        Some(e) => (
            if e.length > 0.0 {
                e.length
            } else {
                default.length
            },
            if e.width > 0.0 {
                e.width
            } else {
                default.width
            },
        ),
        None => (default.length, default.width),
    };
    Object {
        id: g.id,
        position: tf.point(Vec2::new(g.dist_long, g.dist_lat)),
        velocity_rel: tf.rotate(Vec2::new(g.vrel_long, g.vrel_lat)),
        accel_rel: e.map_or(Vec2::ZERO, |e| {
            tf.rotate(Vec2::new(e.arel_long, e.arel_lat))
        }),
        heading: e.map(|e| tf.angle(e.orientation)),
        length,
        width,
        class,
        dyn_prop: g.dyn_prop.to_core(),
        prob_exist: q.and_then(|q| q.prob_of_exist.lower_edge()),
        rcs: g.rcs,
    }
}

/// Relevance for a forward-looking warner: objects ahead of the ego origin before objects
/// behind it, then nearer before farther, then lower ID (so the choice is deterministic).
fn relevance_key(o: &Object) -> (bool, f32, u8) {
    (o.position.x < 0.0, o.position.norm2(), o.id)
}

/// Indices (into the staged list) of the objects a snapshot keeps, in received order: all of
/// them when they fit, else the [`MAX_OBJECTS`] most relevant.
pub(crate) fn select(
    objects: &[Staged],
    tf: &Transform,
    sizes: &ClassSizes,
) -> heapless::Vec<u8, RADAR_MAX_OBJECTS> {
    let n = objects.len().min(RADAR_MAX_OBJECTS);
    if n <= MAX_OBJECTS {
        return (0..n as u8).collect();
    }
    let mut keys: heapless::Vec<(bool, f32, u8), RADAR_MAX_OBJECTS> = heapless::Vec::new();
    for s in objects.iter().take(n) {
        // Capacity equals n's bound, so this cannot fail.
        let _ = keys.push(relevance_key(&to_object(s, tf, sizes)));
    }
    // Keep an object when fewer than MAX_OBJECTS others rank before it (ties broken by
    // position in the list, so ranks are distinct). A rank count rather than a sort: it needs
    // no indexing, so the panic-never check can prove it, and it runs only when the radar
    // reports more than MAX_OBJECTS objects (at most 100² comparisons).
    let before = |a: &(bool, f32, u8), b: &(bool, f32, u8)| {
        a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)).then(a.2.cmp(&b.2))
    };
    let mut idx: heapless::Vec<u8, RADAR_MAX_OBJECTS> = heapless::Vec::new();
    for (i, ki) in keys.iter().enumerate() {
        let rank = keys
            .iter()
            .enumerate()
            .filter(|(j, kj)| before(kj, ki).then(j.cmp(&i)) == core::cmp::Ordering::Less)
            .count();
        if rank < MAX_OBJECTS {
            let _ = idx.push(i as u8);
        }
    }
    idx
}
