//! A stand-in worker answer for driving the sweep panel's state machine in tests (the panel
//! only checks values and directions; real solves are driven in tests/ui_branches.rs).
#![allow(dead_code)] // each test file uses the part it needs

use hcrg::analysis::continuation::Carry;
use hcrg::analysis::sweep::ChunkPlan;
use hcrg::protocol::{ChunkAnswer, Column, Request};
use hcrg::ui::sweep_panel::{Effect, Msg, Send, SweepPanel};

/// A period-1 column at every value of `plan`, handed on from rest.
pub fn fake_answer(plan: &ChunkPlan) -> ChunkAnswer {
    let columns = plan
        .values
        .iter()
        .map(|&value| Column {
            direction: plan.direction,
            value,
            poincare_u: vec![value],
            poincare_du: vec![0.0],
            motion: hcrg::analysis::Motion::Periodic(1),
            period: Some(1),
            lle: -0.1,
            dynamic_factor: 1.0,
        })
        .collect();
    ChunkAnswer {
        columns,
        entry: Carry::REST,
        exit: Carry::REST,
        points: vec![],
    }
}

/// Answer the chunk request `sent` (as dealt by the panel) with [`fake_answer`] at `now_ms`.
pub fn answer_sent(panel: &mut SweepPanel, sent: &Send, now_ms: f64) -> Vec<Effect> {
    let Request::SweepChunk { id, chunk, .. } = &sent.request else {
        panic!("not a chunk: {:?}", sent.request)
    };
    panel.update(
        Msg::Chunk {
            id: *id,
            held: Some(sent.index),
            answer: fake_answer(chunk),
        },
        now_ms,
    )
}

/// A response preset picked on the page (`Msg::ResponsePreset`) at `now_ms`; the effects.
pub fn pick_response_preset(panel: &mut SweepPanel, preset: &str, now_ms: f64) -> Vec<Effect> {
    panel.update(
        Msg::ResponsePreset {
            preset: preset.into(),
        },
        now_ms,
    )
}
