// wheeltrack report, a sweep folder: the design, the table of every point, one chart per
// figure against a chosen key, and the Sobol indices of a saltelli design.
// Top-level functions over common.js (see there).

function metricUnit(m) {
  return m.unit === "N" ? { f: 1e-3, u: "kN" } : m.id === "contact_loss_total" ? { f: 1e3, u: "ms" } : { f: 1, u: m.unit };
}

// Rows shown in the page's table; the CSV has them all.
const SWEEP_TABLE_ROWS = 200;

function sweepKeys() {
  const keys = D.keys && D.keys.length ? D.keys : [D.key];
  const values = D.key_values && D.key_values.length ? D.key_values : [D.values || []];
  const units = D.key_units || [D.key_unit];
  return keys.map((k, i) => ({ name: k, unit: units[i], values: values[i] || [],
    numeric: (values[i] || []).every((v) => typeof v === "number") }));
}

function cellOf(v) {
  return typeof v === "number" ? fmt(v, 6) : String(v);
}

function buildSweepHead(keys, count, ok) {
  const h = D.header;
  const failed = count - ok;
  const study = keys.length > 1 || (D.kind && D.kind !== "grid");
  const head = el("section", { class: "card" });
  root.appendChild(head);
  head.appendChild(el("h1", { text: (study ? "Study of " : "Sweep of ") + keys.map((k) => k.name).join(", ") }));
  head.appendChild(el("p", { class: "subtitle", text: (study ? "Study" : "Sweep") + " report \u00b7 wheeltrack " + h.wheeltrack_version }));
  const keyCells = el("span", {});
  keys.forEach((k, i) => {
    if (i) keyCells.appendChild(document.createTextNode(", "));
    keyCells.appendChild(el("code", { text: k.name }));
    if (k.unit && k.unit !== "-") keyCells.appendChild(document.createTextNode(" [" + unitText(k.unit) + "]"));
  });
  const rows = [["Design", (D.kind || "grid") + ", " + count + " points"], ["Keys", keyCells]];
  if (keys.length === 1 && count <= 30) rows.push(["Values", keys[0].values.map(cellOf).join(", ")]);
  if (keys.length === 1 && D.key_doc) rows.push(["Key", D.key_doc]);
  rows.push(["Status", el("span", {}, tag(ok + " ok", "ok"), " ", failed ? tag(failed + " failed or not run", "bad") : "")],
    ["Case file", el("code", { text: D.case || "" })], ["Run folder", el("code", { text: h.folder })],
    ["Run finished", h.run_at], ["Report generated", h.generated_at]);
  head.appendChild(meta(rows));
}

function buildSweepTable(keys, metrics, count) {
  const shown = Math.min(count, SWEEP_TABLE_ROWS);
  const card = section("Results", (count > shown ? "The first " + shown + " of " + count + " points (all in sweep.csv). " : "One row per point (sweep.csv). ") +
    "Failed points keep their row with the reason.");
  const headers = keys.map((k) => withUnit(k.name, k.unit)).concat(["status"], metrics.map((m) => withUnit(m.short || m.label, metricUnit(m).u)));
  const rows = [];
  for (let r = 0; r < shown; r++) {
    const ok = D.status[r] === "ok";
    rows.push({ className: ok ? null : "failed",
      cells: keys.map((k) => cellOf(k.values[r])).concat([ok ? tag("ok", "ok") : tag(D.status[r], "bad")],
        ok ? metrics.map((m) => fmt(m.values[r] === null ? NaN : m.values[r] * metricUnit(m).f, 5)) : metrics.map(() => "")) });
  }
  const t = table(headers, rows, { numeric: headers.map((_, i) => i !== keys.length) });
  t.classList.add("wrap-headers");
  card.appendChild(t);
  const failures = [];
  for (let r = 0; r < count; r++) if (D.status[r] !== "ok") failures.push(r);
  if (failures.length) {
    card.appendChild(el("h3", { text: "Failed points" }));
    card.appendChild(table(["point"].concat(keys.map((k) => k.name), ["reason"]),
      failures.slice(0, SWEEP_TABLE_ROWS).map((r) => ({ className: "failed", cells: [String(r)].concat(keys.map((k) => cellOf(k.values[r])), [D.errors[r] || ""]) })),
      { numeric: [true].concat(keys.map((k) => k.numeric), [false]) }));
  }
  return failures.length;
}

// One chart per figure against key `k`; a study of several keys as points (the others vary too).
function drawSweepCharts(g, k, metrics, scatter) {
  const order = k.values.map((v, r) => r).filter((r) => typeof k.values[r] === "number").sort((a, b) => k.values[a] - k.values[b]);
  const x = order.map((r) => k.values[r]);
  const keyLabel = withUnit(k.name, k.unit);
  metrics.forEach((m, i) => {
    const mu = metricUnit(m);
    const isCount = m.id === "impacts" || m.id === "contact_loss_intervals";
    chart(g, { title: m.label, x: x, xLabel: keyLabel, xName: k.name, yLabel: withUnit(m.short || m.label, mu.u), integerY: isCount,
      series: [{ label: withUnit(m.short || m.label, mu.u), values: order.map((r) => (m.values[r] === null ? null : m.values[r] * mu.f)),
        color: PALETTE[i % PALETTE.length], points: true, scatter: scatter, width: 2 }],
      height: 240 });
  });
}

function buildSweepCharts(keys, metrics, failures) {
  const numeric = keys.filter((k) => k.numeric);
  if (!numeric.length) return;
  const scatter = keys.length > 1;
  const chartsCard = section("Each figure against a key", (scatter ? "Each point of the study is a dot; the other keys vary too. " : "") + (failures ? "Failed points leave gaps." : ""));
  let g = null;
  if (numeric.length > 1) {
    const select = el("select", { "aria-label": "x axis key" });
    numeric.forEach((k, i) => select.appendChild(el("option", { value: String(i), text: k.name })));
    chartsCard.appendChild(el("p", {}, "x axis: ", select));
    select.addEventListener("change", () => {
      g.remove();
      g = grid(chartsCard, 2);
      drawSweepCharts(g, numeric[Number(select.value)], metrics, scatter);
    });
  }
  g = grid(chartsCard, 2);
  drawSweepCharts(g, numeric[0], metrics, scatter);
}

// The Sobol indices of a saltelli design: a table, and per output a bar chart of the total
// index with the first-order index as dots.
function buildSensitivity() {
  const s = D.sensitivity;
  if (!s || typeof s !== "object" || !Object.keys(s).length) return;
  const card = section("Global sensitivity (Sobol indices)",
    "First-order (Saltelli 2010) and total (Jansen 1999) indices of each output against each key for a saltelli design; first-order indices from given data " +
    "(Plischke et al. 2013, no totals) for any other sampled design; 95 % bootstrap intervals (sensitivity.csv). " +
    "The first-order index is the share of the output's variance a key explains alone; the total index adds its interactions.");
  const rows = [];
  const outputs = Object.keys(s);
  const f = (v) => (v === null || v === undefined ? "\u2013" : fmt(v, 3));
  const interval = (iv) => (iv && iv[0] !== null && iv[0] !== undefined ? "[" + f(iv[0]) + ", " + f(iv[1]) + "]" : "\u2013");
  outputs.forEach((o) => {
    const p = s[o].parameters || {};
    Object.keys(p).forEach((k) => {
      const e = p[k];
      rows.push({ cells: [o, k, f(e.first_order), interval(e.first_interval), f(e.total), interval(e.total_interval),
        String(s[o].rows_used), s[o].method || ""] });
    });
    if (s[o].error) rows.push({ className: "failed", cells: [o, "", "", "", "", "", "", s[o].error] });
  });
  card.appendChild(table(["output", "key", "first order", "95 % interval", "total", "95 % interval", "rows used", "method"], rows,
    { numeric: [false, false, true, false, true, false, true, false] }));
  const g = grid(card, 2);
  outputs.forEach((o) => {
    const p = s[o].parameters;
    if (!p) return;
    const keys = Object.keys(p);
    const totals = keys.some((k) => p[k].total !== null && p[k].total !== undefined);
    const series = totals
      ? [{ label: "total", values: keys.map((k) => p[k].total), color: PALETTE[0] },
        { label: "first order", values: keys.map((k) => p[k].first_order), color: PALETTE[1], points: true, scatter: true }]
      : [{ label: "first order", values: keys.map((k) => p[k].first_order), color: PALETTE[1] }];
    chart(g, { title: o, categories: keys, x: keys.map((_, i) => i), xLabel: "key", yLabel: "Sobol index", bars: true,
      series: series, height: 240 });
  });
}

function buildSweep() {
  const keys = sweepKeys();
  const count = (D.status || []).length;
  const ok = (D.status || []).filter((st) => st === "ok").length;
  const metrics = D.metrics || [];
  buildSweepHead(keys, count, ok);
  buildSensitivity();
  const failures = buildSweepTable(keys, metrics, count);
  buildSweepCharts(keys, metrics, failures);
}
