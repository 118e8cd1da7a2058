// A new fill of the same trial (other options, a held gap accepted) keeps
// the user's review decisions whose gap is still there: the same marker
// and the same 0-based first and last frame. The core applies them again
// (the review request); the others are dropped, and the user is told which.
// Pure functions, tested in Vitest.

// The decisions of a review as they outlive its fill: each with its gap's
// marker name, start and end. `decisions`: Review.decisions(); `item(i)`:
// the review item of gap i.
export function decidedGaps(decisions, item) {
  return decisions
    .map((d) => ({ d, g: item(d.gap) }))
    .filter(({ g }) => g)
    .map(({ d, g }) => {
      const out = { marker: g.marker, start: g.start, end: g.end, action: d.action };
      if (d.method) out.method = d.method;
      if (d.why) out.why = d.why;
      return out;
    });
}

// `previous`: decidedGaps of the last fill; `items`: the new fill's review
// items; can(index, action, method): whether the new review can take it.
// -> {kept: [{index, action, method?, why?}] (for Review.decideMany),
//     dropped: [{...previous one, why it was dropped: `reason`}]}
export function carryDecisions(previous, items, can) {
  const kept = [];
  const dropped = [];
  for (const p of previous) {
    const g = items.find((i) => i.marker === p.marker && i.start === p.start && i.end === p.end);
    if (!g) {
      dropped.push({ ...p, reason: 'its gap changed' });
      continue;
    }
    if (!can(g.index, p.action, p.method)) {
      const reason =
        p.action === 'choose'
          ? `${p.method} did not fill it this time`
          : p.action === 'accept'
            ? 'this fill has nothing to accept there'
            : 'it cannot be applied to this fill';
      dropped.push({ ...p, reason });
      continue;
    }
    const d = { index: g.index, action: p.action };
    if (p.method) d.method = p.method;
    if (p.why) d.why = p.why;
    kept.push(d);
  }
  return { kept, dropped };
}

const plural = (n, word) => `${n} ${word}${n === 1 ? '' : 's'}`;

// What the page says once a new fill has taken the decisions over.
// `frames(p)`: the file's frame numbers of a dropped one's gap, as text.
export function carryText({ kept, dropped }, frames = (p) => `${p.start}–${p.end}`) {
  const parts = [];
  if (kept.length)
    parts.push(`Kept ${plural(kept.length, 'review decision')} from before this fill (same gaps), applied again.`);
  if (dropped.length) {
    const list = dropped.map(
      (p) => `${p.marker} ${frames(p)} (${p.action}${p.method ? ` ${p.method}` : ''}: ${p.reason})`,
    );
    parts.push(`Dropped ${plural(dropped.length, 'decision')}: ${list.join('; ')}.`);
  }
  return parts.join(' ');
}
