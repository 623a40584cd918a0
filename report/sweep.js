// wheeltrack report, a sweep folder: the table of every value and one chart per figure.
// Top-level functions over common.js (see there).

function metricUnit(m) {
  return m.unit === "N" ? { f: 1e-3, u: "kN" } : m.id === "contact_loss_total" ? { f: 1e3, u: "ms" } : { f: 1, u: m.unit };
}

function buildSweep() {
  const h = D.header;
  const values = D.values || [];
  const ok = (D.status || []).filter((st) => st === "ok").length;
  const failed = values.length - ok;
  const keyLabel = withUnit(D.key, D.key_unit);
  const head = el("section", { class: "card" });
  root.appendChild(head);
  head.appendChild(el("h1", { text: "Sweep of " + D.key }));
  head.appendChild(el("p", { class: "subtitle", text: "Sweep report \u00b7 wheeltrack " + h.wheeltrack_version }));
  head.appendChild(meta([
    ["Swept key", el("span", {}, el("code", { text: D.key }), D.key_unit && D.key_unit !== "-" ? " [" + unitText(D.key_unit) + "]" : "", D.key_doc ? " \u2014 " + D.key_doc : "")],
    ["Values", values.length + " (" + values.map((v) => fmt(v)).join(", ") + ")"],
    ["Status", el("span", {}, tag(ok + " ok", "ok"), " ", failed ? tag(failed + " failed", "bad") : "")],
    ["Case file", el("code", { text: D.case || "" })],
    ["Run folder", el("code", { text: h.folder })],
    ["Run finished", h.run_at],
    ["Report generated", h.generated_at],
  ]));

  // Table.
  const card = section("Results", "One row per value (sweep.json). Failed values keep their row with the reason.");
  const metrics = D.metrics || [];
  const headers = [keyLabel, "status"].concat(metrics.map((m) => withUnit(m.short || m.label, metricUnit(m).u)));
  const rows = values.map((v, r) => ({
    className: D.status[r] === "ok" ? null : "failed",
    cells: [fmt(v, 6), D.status[r] === "ok" ? tag("ok", "ok") : tag("failed", "bad")].concat(
      D.status[r] === "ok" ? metrics.map((m) => fmt(m.values[r] === null ? NaN : m.values[r] * metricUnit(m).f, 5)) : metrics.map(() => "")),
  }));
  const t = table(headers, rows, { numeric: headers.map((_, i) => i !== 1) });
  t.classList.add("wrap-headers");
  card.appendChild(t);
  const failures = values.map((v, r) => [v, D.status[r], D.errors[r]]).filter((x) => x[1] !== "ok");
  if (failures.length) {
    card.appendChild(el("h3", { text: "Failed values" }));
    card.appendChild(table([keyLabel, "reason"], failures.map((f) => ({ className: "failed", cells: [fmt(f[0], 6), f[2] || ""] })), { numeric: [true, false] }));
  }

  // One chart per figure.
  const chartsCard = section("Each figure against " + D.key, failures.length ? "Failed values leave gaps." : "");
  const g = grid(chartsCard, 2);
  const x = values.slice();
  metrics.forEach((m, i) => {
    const mu = metricUnit(m);
    const isCount = m.id === "impacts" || m.id === "contact_loss_intervals";
    chart(g, { title: m.label, x: x, xLabel: keyLabel, xName: D.key, yLabel: withUnit(m.short || m.label, mu.u), integerY: isCount,
      series: [{ label: withUnit(m.short || m.label, mu.u), values: m.values.map((v) => (v === null ? null : v * mu.f)), color: PALETTE[i % PALETTE.length], points: true, width: 2 }],
      height: 240 });
  });
}
