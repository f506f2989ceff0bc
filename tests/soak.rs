//! The soak: random corrections, undos and redos on a Blocks corpus model with the analyses
//! running. Its own test binary, as it counts the whole process's memory.

mod common;

use bevy::prelude::*;
use common::{create_app, run_until_idle, run_until_idle_within, run_until_loaded};
use printready::editing::history::{Corrections, Edit};
use printready::model::current::{CurrentModel, Profile};
use printready::steps::balance::analysis::BalanceAnalysis;
use printready::steps::connectedness::ConnectednessAnalysis;
use printready::steps::step::StepColours;
use printready::steps::strength::analysis::StrengthAnalysis;
use printready::steps::suggestions::SuggestionsAnalysis;
use printready_core::edit::corrections::Correction;
use std::alloc::{GlobalAlloc, Layout, System};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

/// A Blocks model from the corpus (`../shared/corpus`), or `None` with a message when it is absent.
fn corpus_model(relative: &str) -> Option<PathBuf> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/corpus").join(relative);
    if path.is_file() {
        return Some(path);
    }
    assert!(std::env::var("CI").is_err(), "corpus missing at {} under CI", path.display());
    eprintln!("corpus absent at {}: skipped", path.display());
    None
}

/// The system allocator, counting the bytes live now and at most: what the soak's memory check
/// reads (the resident size keeps what the allocator has freed, so it cannot tell a leak).
struct CountingAllocator;

static LIVE_BYTES: AtomicUsize = AtomicUsize::new(0);
static PEAK_BYTES: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let live = LIVE_BYTES.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK_BYTES.fetch_max(live, Ordering::Relaxed);
        }
        p
    }

    unsafe fn dealloc(&self, p: *mut u8, layout: Layout) {
        unsafe { System.dealloc(p, layout) };
        LIVE_BYTES.fetch_sub(layout.size(), Ordering::Relaxed);
    }
}

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

fn live_mib() -> usize {
    LIVE_BYTES.load(Ordering::Relaxed) >> 20
}

/// This process's peak resident size in MiB (Linux; zero elsewhere).
fn peak_resident_mib() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let kib =
        status.lines().find_map(|l| l.strip_prefix("VmHWM:")).and_then(|v| v.split_whitespace().next()?.parse().ok());
    kib.unwrap_or(0) / 1024
}

/// `ops` random corrections, undos and redos on the Blocks mailbox with the analyses running (a
/// few frames between, so most results arrive for a model already changed again), at most
/// `DEEPEST` corrections deep so the model stays the size a child's would. Checks that no result
/// is ever for a revision the model has not reached, that what is shown is of the model as it is
/// then, and that the results in the end are those of the final model; returns the live memory
/// (MiB) with everything undone and analysed again.
fn soak(app: &mut App, ops: usize, mut seed: u64) -> usize {
    const DEEPEST: usize = 12;
    run_until_idle(app);
    let live_at_start = live_mib();
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    };
    for op in 0..ops {
        let current = app.world().resource::<CurrentModel>();
        let model = current.model();
        let corner = |r: u64| model.positions[(r % model.positions.len() as u64) as usize];
        let deep = app.world().resource::<Corrections>().history.corrections().count() >= DEEPEST;
        let edit = match next() % 7 {
            _ if deep => Edit::Undo,
            0 => Edit::Apply(Correction::AddPedestal { height: 1.0 + (next() % 8) as f64 }),
            1 => Edit::Apply(Correction::FlattenGround { fraction: 0.05 + (next() % 20) as f64 / 100.0 }),
            2 => Edit::Apply(Correction::AddStrut { from: corner(next()), to: corner(next()), radius: 0.02 }),
            3 => Edit::Apply(Correction::Thicken { centre: corner(next()), radius: 0.1, amount: 0.01 }),
            4 | 5 => Edit::Undo,
            _ => Edit::Redo,
        };
        app.world_mut().write_message(edit);
        for _ in 0..1 + next() % 3 {
            app.update();
            let world = app.world();
            let revision = world.resource::<CurrentModel>().revision();
            let newest = [
                world.resource::<ConnectednessAnalysis>().result.as_ref().map(|(r, _)| *r),
                world.resource::<BalanceAnalysis>().result.as_ref().map(|(r, _)| *r),
                world.resource::<StrengthAnalysis>().result.as_ref().map(|(r, _)| *r),
                world.resource::<SuggestionsAnalysis>().result.as_ref().map(|(r, _)| *r),
            ];
            assert!(
                newest.iter().flatten().all(|r| *r <= revision),
                "a result from the future: {newest:?} at {revision}"
            );
            shows_only_the_current_model(world, op % 10 == 0);
        }
    }
    run_until_idle_within(app, 300);
    let world = app.world();
    let current = world.resource::<CurrentModel>();
    let profile = &world.resource::<Profile>().0;
    let recomputed = printready_core::analysis::balance::analyse(
        current.model(),
        &printready_core::volume::solid::Solid::build(current.model(), profile),
        profile,
    );
    let balance = world.resource::<BalanceAnalysis>().current(current.revision()).expect("the final model's balance");
    assert_eq!(*balance, recomputed, "shown for the final model");
    let (revisions, triangles) = (current.revision(), current.model().triangles.len());
    while app.world().resource::<Corrections>().history.can_undo() {
        app.world_mut().write_message(Edit::Undo);
        app.update();
    }
    run_until_idle_within(app, 300);
    let live_undone = live_mib();
    eprintln!(
        "soak: {ops} edits, {revisions} revisions, {triangles} triangles at the end; live memory {live_at_start} MiB at the start, {live_undone} MiB with everything undone, {} MiB at the peak; peak resident {} MiB",
        PEAK_BYTES.load(Ordering::Relaxed) >> 20,
        peak_resident_mib()
    );
    live_undone
}

/// What is shown is of the current model: the step's colours one per triangle it has, the pieces
/// of every triangle it has, and (where `recompute`) its balance what the core finds for it now.
fn shows_only_the_current_model(world: &World, recompute: bool) {
    let current = world.resource::<CurrentModel>();
    let (revision, triangles) = (current.revision(), current.model().triangles.len());
    for (step, painted, colours) in world.resource::<StepColours>().all() {
        assert!(painted != revision || colours.len() == triangles, "{step:?}'s colours are of another model");
    }
    if let Some(pieces) = world.resource::<ConnectednessAnalysis>().current(revision) {
        assert_eq!(pieces.triangle_group.len(), triangles, "the pieces shown are of another model");
    }
    if let (true, Some(shown)) = (recompute, world.resource::<BalanceAnalysis>().current(revision)) {
        let profile = &world.resource::<Profile>().0;
        let solid = printready_core::volume::solid::Solid::build(current.model(), profile);
        let now = printready_core::analysis::balance::analyse(current.model(), &solid, profile);
        assert_eq!(*shown, now, "the balance shown is of another model");
    }
}

/// The mailbox soaked twice: the memory live with everything undone is what it was when the model
/// was opened, after each round, so edits do not leak.
fn soak_twice(ops: usize) {
    let Some(path) =
        corpus_model("blocks/icosa-foundation__open-blocks/Assets/Mogwai/Design/Models/poly-mailbox/poly-mailbox.obj")
    else {
        return;
    };
    let mut app = create_app(path);
    run_until_loaded(&mut app);
    run_until_idle(&mut app);
    let opened = live_mib();
    for (round, seed) in [(ops / 2, 0x9E37_79B9_7F4A_7C15), (ops - ops / 2, 0x2545_F491_4F6C_DD1D)] {
        let undone = soak(&mut app, round, seed);
        assert!(
            undone <= opened + 8,
            "edits leak: {opened} MiB live when opened, {undone} MiB after {round} edits undone"
        );
    }
}

#[test]
fn a_short_soak_of_random_edits_never_shows_a_stale_result_nor_leaks() {
    soak_twice(120);
}

/// `cargo make soak`: a thousand edits (SOAK_OPS for more or fewer).
#[test]
#[ignore]
fn a_long_soak_of_random_edits() {
    soak_twice(std::env::var("SOAK_OPS").ok().and_then(|n| n.parse().ok()).unwrap_or(1000));
}
