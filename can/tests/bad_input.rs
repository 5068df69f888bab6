//! Bad input: typed errors with the ID they came from, counted by kind; unknown IDs ignored
//! and counted; flagged values counted; nothing of it reaches a snapshot.

mod common;
use common::*;

use edrf_can::{classify, Assembler, CanFrame, FrameError, MessageKind};
use embedded_can::{ExtendedId, Frame, StandardId};

#[test]
fn classifier_errors_are_typed() {
    let wrong_dlc = CanFrame::standard(0x60B, &[0; 7]).unwrap();
    assert_eq!(
        classify(&wrong_dlc, 0),
        Err(FrameError::WrongDlc {
            kind: MessageKind::ObjGeneral,
            dlc: 7
        })
    );
    let remote = CanFrame::new_remote(StandardId::new(0x60A).unwrap(), 4).unwrap();
    assert_eq!(
        classify(&remote, 0),
        Err(FrameError::Remote {
            kind: MessageKind::ObjStatus
        })
    );
    let ext = CanFrame::new(ExtendedId::new(0x60B).unwrap(), &[0; 8]).unwrap();
    assert_eq!(
        classify(&ext, 0),
        Err(FrameError::ExtendedId {
            kind: MessageKind::ObjGeneral
        })
    );
    let foreign_ext = CanFrame::new(ExtendedId::new(0x18FF_0001).unwrap(), &[0; 8]).unwrap();
    assert_eq!(
        classify(&foreign_ext, 0),
        Err(FrameError::UnknownId {
            id: 0x18FF_0001,
            extended: true
        })
    );
    let err = CanFrame::error(0x004, &[0, 4, 0, 0, 0, 0, 0, 0]);
    assert_eq!(classify(&err, 0), Err(FrameError::ErrorFrame { id: 0x004 }));
    let unknown = CanFrame::standard(0x123, &[1, 2]).unwrap();
    assert_eq!(
        classify(&unknown, 0),
        Err(FrameError::UnknownId {
            id: 0x123,
            extended: false
        })
    );
    assert_eq!(
        classify(
            &CanFrame::standard(0x60A, &[0x0C, 0x12, 0x34, 0x10]).unwrap(),
            0
        ),
        Ok((MessageKind::ObjStatus, &[0x0C, 0x12, 0x34, 0x10][..]))
    );
}

#[test]
fn the_assembler_counts_every_kind_and_keeps_the_last_with_its_id() {
    let mut asm = Assembler::new(config(false, false));
    let mut frames = vec![status(2, 1), general(1, 5.0, 0.0)];
    // A bad copy of each kind in the middle of a cycle, none of which may count as object 2.
    frames.push(CanFrame::standard(0x60B, &[2, 0, 0, 0, 0, 0, 0]).unwrap());
    frames.push(CanFrame::new_remote(StandardId::new(0x60B).unwrap(), 8).unwrap());
    frames.push(CanFrame::new(ExtendedId::new(0x60B).unwrap(), &[2, 0, 0, 0, 0, 0, 0, 0]).unwrap());
    frames.push(CanFrame::error(0x20, &[0; 8]));
    frames.push(CanFrame::standard(0x7FF, &[]).unwrap());
    frames.push(CanFrame::standard(0x61B, &[2, 0, 0, 0, 0, 0, 0, 0]).unwrap()); // sensor 1
    let ev = feed(&mut asm, &frames, t(0));
    assert!(ev.is_empty(), "no bad frame completes the cycle: {ev:?}");
    let d = asm.diagnostics();
    assert_eq!(d.bad.wrong_dlc, 1);
    assert_eq!(d.bad.remote, 1);
    assert_eq!(d.bad.extended_id, 1);
    assert_eq!(d.bad.error_frame, 1);
    assert_eq!(d.unknown_ids, 2);
    assert_eq!(d.bad_frames(), 4);
    assert_eq!(d.frames.obj_general, 1);
    assert_eq!(
        d.last_bad_frame,
        Some((FrameError::ErrorFrame { id: 0x20 }, t(5)))
    );
    let ev = push(&mut asm, &general(2, 6.0, 0.0), t(20));
    assert!(matches!(ev.as_slice(), [Ev::Cycle(s)] if s.objects.len() == 2));
}

#[test]
fn flagged_values_are_counted_but_frames_still_used() {
    let mut asm = Assembler::new(config(true, true));
    let mut q = [0u8; 7];
    q.copy_from_slice(quality(1, 0).data());
    q[6] |= 0b0001_1100; // MeasState 7 (undefined)
    let frames = [
        status(1, 1),
        general(1, 5.0, 0.0),
        CanFrame::standard(0x60C, &q).unwrap(),
        extended(1, 7),
    ];
    let ev = feed(&mut asm, &frames, t(0));
    assert!(matches!(ev.as_slice(), [Ev::Cycle(s)] if s.objects[0].prob_exist.is_none()));
    let f = asm.diagnostics().flagged;
    assert_eq!(
        (f.prob_exist_invalid, f.meas_state_unknown, f.reserved_class),
        (1, 1, 1)
    );
    let mut rs = [0u8; 8];
    rs.copy_from_slice(radar_state(true, true).data());
    rs[5] |= 0b0001_1000; // OutputTypeCfg 3
    push(&mut asm, &CanFrame::standard(0x201, &rs).unwrap(), t(10));
    assert_eq!(asm.diagnostics().flagged.output_type_unknown, 1);
}
