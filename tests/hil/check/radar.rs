//! Radar cycles as they appear on the bus: a 0x60A Obj_0_Status followed by the object
//! frames (0x60B-0x60D) of that cycle. The "last frame" of a cycle is the last object-list
//! frame before the next 0x60A, which is the frame after which the assembler can complete it.

use edrf_can::wire::obj_general;

use crate::log::Rec;

/// Object-list identifiers of sensor 0 (the fixtures' sensor).
const OBJ_STATUS: u32 = 0x60A;
const OBJ_FIRST: u32 = 0x60A;
const OBJ_LAST: u32 = 0x60D;
const OBJ_GENERAL: u32 = 0x60B;

/// One object as the radar reported it in a cycle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Seen {
    /// Radar object ID.
    pub id: u8,
    /// DistLong, m.
    pub dist_long: f32,
    /// DistLat, m.
    pub dist_lat: f32,
    /// VrelLong, m/s.
    pub vrel_long: f32,
}

impl Seen {
    /// Range over closing speed from the radar's own numbers; `None` when not closing.
    pub fn ttc(&self) -> Option<f32> {
        (self.vrel_long < -0.05).then(|| self.dist_long / -self.vrel_long)
    }
}

/// One radar cycle on the bus.
#[derive(Clone, Debug, PartialEq)]
pub struct Cycle {
    /// Time of its 0x60A.
    pub start_us: u64,
    /// Time of its last object-list frame.
    pub last_us: u64,
    /// Index of the last frame in the frame list.
    pub last_index: usize,
    /// Obj_MeasCounter.
    pub meas_counter: u16,
    /// Obj_NofObjects announced.
    pub announced: u8,
    /// The objects (0x60B) received.
    pub objects: Vec<Seen>,
}

fn is_object_list(r: &Rec) -> bool {
    !r.extended && (OBJ_FIRST..=OBJ_LAST).contains(&r.id)
}

/// The cycles of a frame list, in order.
pub fn cycles(recs: &[Rec]) -> Vec<Cycle> {
    let mut out: Vec<Cycle> = Vec::new();
    for (i, r) in recs.iter().enumerate() {
        if !is_object_list(r) {
            continue;
        }
        if r.id == OBJ_STATUS {
            let d = &r.data;
            out.push(Cycle {
                start_us: r.t_us,
                last_us: r.t_us,
                last_index: i,
                meas_counter: d.get(1..3).map_or(0, |b| u16::from_be_bytes([b[0], b[1]])),
                announced: d.first().copied().unwrap_or(0),
                objects: Vec::new(),
            });
            continue;
        }
        let Some(c) = out.last_mut() else { continue };
        c.last_us = r.t_us;
        c.last_index = i;
        if r.id == OBJ_GENERAL {
            if let Ok(p) = obj_general::Packet::new_checked(&r.data[..]) {
                let o = obj_general::Repr::parse(&p);
                c.objects.push(Seen {
                    id: o.id,
                    dist_long: o.dist_long,
                    dist_lat: o.dist_lat,
                    vrel_long: o.vrel_long,
                });
            }
        }
    }
    out
}
