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
    let mut idx: heapless::Vec<u8, RADAR_MAX_OBJECTS> =
        (0..objects.len().min(RADAR_MAX_OBJECTS) as u8).collect();
    if idx.len() > MAX_OBJECTS {
        let mut keys: heapless::Vec<(bool, f32, u8), RADAR_MAX_OBJECTS> = heapless::Vec::new();
        for s in objects {
            // Capacity equals idx's, so this cannot fail.
            let _ = keys.push(relevance_key(&to_object(s, tf, sizes)));
        }
        idx.sort_unstable_by(|&a, &b| {
            let (ka, kb) = (keys[usize::from(a)], keys[usize::from(b)]);
            ka.0.cmp(&kb.0)
                .then(ka.1.total_cmp(&kb.1))
                .then(ka.2.cmp(&kb.2))
        });
        idx.truncate(MAX_OBJECTS);
        idx.sort_unstable();
    }
    idx
}
