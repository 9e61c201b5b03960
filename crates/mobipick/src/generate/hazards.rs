//! What goes wrong: injected faults (navigation, e-stop) and world events
//! (objects moved, appearing, disappearing; tables blocked), at the set rates.

use super::file::{EventKind, FaultKind, FileEvent, FileFault, FileObject, FileTable};
use super::{layout, r1, GeneratorSettings};
use opmodel::Rng;

/// Navigation faults per table, and e-stops in separate thirds of the limit.
pub fn faults(
    s: &GeneratorSettings,
    tables: &[FileTable],
    limit: f64,
    rng: &mut Rng,
) -> Vec<FileFault> {
    let none = FileFault {
        kind: FaultKind::Navigation,
        table: None,
        count: None,
        after_explore: None,
        at: None,
        duration: None,
    };
    let mut faults = Vec::new();
    for t in tables {
        if rng.chance(s.faults.navigation) {
            faults.push(FileFault {
                table: Some(t.name.clone()),
                count: Some(1 + rng.below(3) as u32),
                after_explore: Some(rng.chance(0.5)),
                ..none.clone()
            });
        }
    }
    // Each e-stop starts in the first half of its third and ends before
    // the third does: two never overlap (the world pairs engage and release).
    let third = limit / 3.0;
    for i in 0..3 {
        if rng.chance(s.faults.e_stop) {
            let at = r1(third * i as f64 + rng.uniform(0.0, third / 2.0));
            let duration = r1(rng.uniform(0.2, 1.0) * (0.45 * third).min(120.0));
            faults.push(FileFault {
                kind: FaultKind::EStop,
                at: Some(at),
                duration: Some(duration),
                ..none.clone()
            });
        }
    }
    faults
}

/// At most one event per object and per source table, each at a time in
/// the first 80 % of the limit or after a source table is perceived.
pub fn events(
    s: &GeneratorSettings,
    lab: &mut layout::Lab,
    sources: &[usize],
    objects: &[FileObject],
    placed: &[usize],
    limit: f64,
    rng: &mut Rng,
) -> Vec<FileEvent> {
    let blank = |kind| FileEvent {
        kind,
        object: None,
        table: None,
        x: None,
        y: None,
        duration: None,
        at: None,
        after_perceived: None,
        after_base_perceived: None,
    };
    let mut events = Vec::new();
    for (o, obj) in objects.iter().enumerate() {
        if !rng.chance(s.event_rate) {
            continue;
        }
        let mut e = match rng.below(3) {
            0 => {
                // To another source table if there is one, else elsewhere on its own.
                let others: Vec<usize> =
                    sources.iter().copied().filter(|&t| t != placed[o]).collect();
                let to =
                    if others.is_empty() { placed[o] } else { others[rng.below(others.len())] };
                let free = &mut lab.free[to];
                let (x, y) = if free.is_empty() {
                    let all = layout::slots(lab.tables[to].depth, lab.tables[to].width);
                    all[rng.below(all.len())]
                } else {
                    free.swap_remove(rng.below(free.len()))
                };
                FileEvent {
                    table: Some(lab.tables[to].name.clone()),
                    x: Some(x),
                    y: Some(y),
                    ..blank(EventKind::Move)
                }
            }
            1 => blank(EventKind::Appear),
            _ => blank(EventKind::Disappear),
        };
        e.object = Some(obj.name.clone());
        trigger(&mut e, &lab.tables, sources, limit, rng);
        events.push(e);
    }
    for &t in sources {
        if rng.chance(s.event_rate) {
            let mut e = FileEvent {
                table: Some(lab.tables[t].name.clone()),
                duration: Some(r1(rng.uniform(30.0, 300.0))),
                ..blank(EventKind::Block)
            };
            trigger(&mut e, &lab.tables, sources, limit, rng);
            events.push(e);
        }
    }
    events
}

/// Set an event's trigger: a time half the draws, else a source table's perception.
fn trigger(e: &mut FileEvent, tables: &[FileTable], sources: &[usize], limit: f64, rng: &mut Rng) {
    let table = |rng: &mut Rng| tables[sources[rng.below(sources.len())]].name.clone();
    match rng.below(4) {
        0 | 1 => e.at = Some(r1(rng.uniform(0.0, 0.8 * limit))),
        2 => e.after_perceived = Some(table(rng)),
        _ => e.after_base_perceived = Some(table(rng)),
    }
}
