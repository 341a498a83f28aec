//! The hierarchy's invariants, checked by walking it.

use super::{Bvh, Node, Slot, MAX_DEPTH, WIDTH};
use crate::geometry::Aabb;

/// Checks that every triangle lies in exactly one leaf, that the leaf order is a permutation of
/// the input, that child boxes lie inside their parents' and leaf boxes contain their triangles'
/// corners, that no node is empty, that every node is reached once and that the depth is within
/// [`MAX_DEPTH`]. Returns a message naming the first node at fault.
pub(super) fn validate(bvh: &Bvh) -> Result<(), String> {
    let (nodes, triangles, indices) = (&bvh.nodes, &bvh.triangles, &bvh.indices);
    if indices.len() != triangles.len() {
        return Err(format!("{} triangles but {} leaf-order indices", triangles.len(), indices.len()));
    }
    // The leaf order must be a permutation of the input indices.
    let mut seen = vec![false; indices.len()];
    for (slot, &i) in indices.iter().enumerate() {
        match seen.get_mut(i as usize) {
            Some(s) if !*s => *s = true,
            Some(_) => return Err(format!("triangle {i} appears twice in the leaf order (slot {slot})")),
            None => return Err(format!("slot {slot} names triangle {i} of {}", indices.len())),
        }
    }
    if triangles.is_empty() {
        return if nodes.is_empty() { Ok(()) } else { Err(format!("no triangles but {} nodes", nodes.len())) };
    }
    if nodes.is_empty() {
        return Err(format!("{} triangles but no nodes", triangles.len()));
    }

    // Walk from the root: each node once, children after their parent, boxes nested.
    let mut covered = vec![false; triangles.len()];
    let mut reached = vec![false; nodes.len()];
    let unbounded = Aabb { min: crate::geometry::DVec3::NEG_INFINITY, max: crate::geometry::DVec3::INFINITY };
    let mut stack = vec![(0usize, 0usize, unbounded)];
    while let Some((index, depth, parent)) = stack.pop() {
        if depth > MAX_DEPTH {
            return Err(format!("node {index} at depth {depth}, deeper than {MAX_DEPTH}"));
        }
        if std::mem::replace(&mut reached[index], true) {
            return Err(format!("node {index} is reached twice"));
        }
        let node = &nodes[index];
        if !(0..WIDTH).any(|i| node.is_used(i)) {
            return Err(format!("node {index} has no children"));
        }
        for slot in 0..WIDTH {
            check_slot(bvh, node, index, slot, &parent, &mut covered, &mut |child, b| {
                stack.push((child, depth + 1, b))
            })?;
        }
    }
    if let Some(slot) = covered.iter().position(|c| !c) {
        return Err(format!("triangle {} (slot {slot}) lies in no leaf", indices[slot]));
    }
    if let Some(index) = reached.iter().position(|r| !r) {
        return Err(format!("node {index} is not reached from the root"));
    }
    Ok(())
}

/// Checks child `slot` of node `index`, marks a leaf's triangles in `covered` and hands a child
/// node, with its box, to `descend`.
fn check_slot(
    bvh: &Bvh,
    node: &Node,
    index: usize,
    slot: usize,
    parent: &Aabb,
    covered: &mut [bool],
    descend: &mut impl FnMut(usize, Aabb),
) -> Result<(), String> {
    let b = bvh.slot_aabb(node, slot);
    let kind = node.slot(slot);
    if kind == Slot::Empty {
        if (0..6).any(|row| node.bounds[row][slot] != f32::INFINITY) {
            return Err(format!("node {index}: unused slot {slot} has a box {b:?}"));
        }
        return Ok(());
    }
    if !(b.min.cmple(b.max).all()) {
        return Err(format!("node {index}, slot {slot}: empty or NaN box {b:?}"));
    }
    if !(parent.min.cmple(b.min).all() && b.max.cmple(parent.max).all()) {
        return Err(format!("node {index}, slot {slot}: box {b:?} is not inside its parent's {parent:?}"));
    }
    let (first, count) = match kind {
        Slot::Node(child) => {
            if child <= index || child >= bvh.nodes.len() {
                return Err(format!("node {index}, slot {slot}: child node {child} of {}", bvh.nodes.len()));
            }
            descend(child, b);
            return Ok(());
        }
        Slot::Leaf { first, count } => (first, count),
        Slot::Empty => return Ok(()),
    };
    if first + count > bvh.triangles.len() {
        return Err(format!(
            "node {index}, slot {slot}: leaf holds slots {first}..{} of {}",
            first + count,
            bvh.triangles.len()
        ));
    }
    for (t, covered) in covered.iter_mut().enumerate().skip(first).take(count) {
        if std::mem::replace(covered, true) {
            return Err(format!("triangle slot {t} lies in two leaves (the second in node {index}, slot {slot})"));
        }
        if let Some(corner) = bvh.triangles[t].iter().find(|p| !(b.min.cmple(**p).all() && p.cmple(b.max).all())) {
            return Err(format!(
                "node {index}, slot {slot}: corner {corner} of triangle {} lies outside the leaf box {b:?}",
                bvh.indices[t]
            ));
        }
    }
    Ok(())
}
