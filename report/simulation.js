// wheeltrack report, a simulate folder: the run's header and key results, the rail, the
// sleepers, the contact, q(x), the vehicle masses, the wheel profile and every channel.
// Top-level functions over common.js (see there).

// "chord flat, length 100 mm, depth 2.53 mm" from the case parameters.
function describeDefect(pv) {
  const type = pv("wheel.defect.type");
  if (type === undefined) return undefined;
  if (type === "none") return "none";
  if (type === "table") return "measured table of " + (pv("wheel.defect.table_angle") || []).length + " points";
  const L = pv("wheel.defect.length"), R = pv("wheel.radius");
  let depth = pv("wheel.defect.depth");
  if (type === "chord" && L !== undefined && R !== undefined) depth = R - Math.sqrt(R * R - (L / 2) * (L / 2));
  return type + " flat" + (L !== undefined ? ", length " + fmt(L * 1e3) + " mm" : "") +
    (depth !== undefined ? ", depth " + fmt(depth * 1e3) + " mm" + (type === "chord" ? " (from L and R_W)" : "") : "") +
    (pv("wheel.defect.angle") !== undefined ? ", centre at " + fmt(pv("wheel.defect.angle")) + " rad" : "");
}

// What every section of a simulation report uses.
function simulationContext() {
  const s = D.summary, h = D.header;
  const P = parameterLookup(D.parameters);
  const pv = (key) => (P[key] ? P[key].value : undefined);
  const files = D.files || {};
  const masses = pv("vehicle.names") || Object.keys(s.accel_g || {});
  const impacts = (s.impacts || []).map((e) => e.time_s);
  const bands = (s.contact_loss || []).map((l) => [l.start_s, l.end_s]);
  const perBay = pv("track.elements_per_bay");
  const timeLabel = "time [s]";
  const lossNote = bands.length ? "Shaded: contact loss; dashed lines: impacts." : impacts.length ? "Dashed lines: impacts." : "";
  return { s, h, P, pv, files, masses, impacts, bands, perBay, timeLabel, lossNote };
}

// The header card and the key results.
function simulationHeader(c) {
  const { s, h, pv, files, masses, impacts, bands, perBay, timeLabel, lossNote } = c;
  // Header.
  const head = el("section", { class: "card" });
  root.appendChild(head);
  head.appendChild(el("h1", { text: s.case || h.folder_name }));
  head.appendChild(el("p", { class: "subtitle", text: "Simulation report \u00b7 wheeltrack " + (s.version || h.wheeltrack_version) }));
  const defectText = describeDefect(pv);
  const solver = s.solver || {};
  head.appendChild(meta([
    ["Run folder", el("code", { text: h.folder })],
    ["Run finished", h.run_at],
    ["Report generated", h.generated_at],
    ["Model", s.dofs + " unknowns; " + (solver.integrator || "")],
    ["Time steps", (solver.steps || "?") + " of " + fmt(pv("simulation.time_step")) + " s over " + fmt(pv("simulation.duration")) + " s" +
      (pv("output.every") > 1 ? "; written every " + pv("output.every") + " steps" : "")],
    ["Vehicle speed", pv("vehicle.speed_kmh") !== undefined ? fmt(pv("vehicle.speed_kmh")) + " km/h" : undefined],
    ["Wheel defect", defectText],
    ["Contact model", pv("contact.model")],
    ["Wall time", fmt(s.wall_time_s, 3) + " s; " + (solver.newton_iterations || 0) + " contact iterations (at most " + (solver.max_newton_iterations_per_step || 0) + " in a step)"],
  ]));
  if (D.parameters) head.appendChild(parameterTable(D.parameters));

  // Key results.
  keyResults(section("Key results", "From summary.json. Impacts and contact loss are defined in docs/theory.md (\"Events\")."), s, masses);
}

// Rail (paper figs. 5 and 6).
function railSection(c) {
  const { s, h, pv, files, masses, impacts, bands, perBay, timeLabel, lossNote } = c;
  const rail = files.rail;
  if (rail) {
    const locations = [];
    for (const c of rail.channels) {
      const m = /^(.*)_displacement$/.exec(c.name);
      if (m) locations.push(m[1]);
    }
    const locationLabel = (loc) => {
      const m = /^node(\d+)$/.exec(loc);
      if (m && perBay) {
        const sleeper = (Number(m[1]) - 1) / perBay + 1;
        return "node " + m[1] + (Number.isInteger(sleeper) ? " (sleeper " + sleeper + ")" : "");
      }
      const x = /^x(.*)m$/.exec(loc);
      return x ? "x = " + x[1] + " m" : loc;
    };
    const card = section("Rail", "Displacements are positive downwards. Paper figs. 5 and 6.");
    const x = rail.x.values;
    chart(grid(card), {
      title: "Rail displacement", sub: "fig. 5; " + locations.map(locationLabel).join(", "),
      x: x, xLabel: timeLabel, yLabel: "displacement [mm]", sync: "time", bands: bands, marks: impacts,
      series: locations.map((loc) => ({ label: locationLabel(loc), values: scaled(channelOf(rail, loc + "_displacement").values, 1e3) })),
      legendNote: lossNote,
    });
    const accelGrid = grid(card, 2);
    for (const loc of locations) {
      const raw = channelOf(rail, loc + "_accel");
      const lp = rail.channels.find((c) => c.name.startsWith(loc + "_accel_lp"));
      const series = [];
      if (lp) {
        const hz = /_accel_lp(.*)Hz$/.exec(lp.name);
        series.push({ label: "low-pass " + (hz ? hz[1] + " Hz" : ""), values: lp.values, color: "#1f77b4", width: 1.25 });
      }
      if (raw) series.push({ label: "raw" + (lp ? " (click to show)" : ""), values: raw.values, color: "#9aa3ad", width: 1, show: !lp });
      chart(accelGrid, {
        title: "Rail acceleration, " + locationLabel(loc), sub: "fig. 6",
        x: x, xLabel: timeLabel, yLabel: "acceleration [m/s\u00b2]", sync: "time", bands: bands, marks: impacts,
        series: series, height: 230,
      });
    }
    card.appendChild(el("p", { class: "note", text: "Raw rail accelerations above ~20 kHz depend on the time step and the mesh; the low-pass filtered channel is the one to read (docs/user-guide.md)." }));
  }
}

// Sleepers and ballast.
function trackSection(c) {
  const { s, h, pv, files, masses, impacts, bands, perBay, timeLabel, lossNote } = c;
  const track = files.track;
  if (track) {
    const sleepers = [];
    for (const c of track.channels) {
      const m = /^sleeper(\d+)_displacement$/.exec(c.name);
      if (m) sleepers.push(Number(m[1]));
    }
    if (!sleepers.length) return;  // track.csv holds the nonlinear supports' channels alone
    const card = section("Sleepers and ballast", "Displacements are positive downwards.");
    const g = grid(card, 2);
    chart(g, {
      title: "Sleeper displacement", sub: sleepers.map((n) => "sleeper " + n).join(", "),
      x: track.x.values, xLabel: timeLabel, yLabel: "displacement [mm]", sync: "time", bands: bands, marks: impacts,
      series: sleepers.map((n) => ({ label: "sleeper " + n, values: scaled(channelOf(track, "sleeper" + n + "_displacement").values, 1e3) })),
    });
    // The sleeper nearest the wheel at the first impact (else the first).
    let chosen = sleepers[0];
    const spacing = pv("track.sleeper_spacing");
    const vehicle = files.vehicle;
    const wheel = channelOf(vehicle, "wheel_position");
    if (impacts.length && wheel && spacing) {
      const xs = vehicle.x.values;
      let k = 0;
      while (k < xs.length - 1 && xs[k] < impacts[0]) k++;
      const position = wheel.values[k];
      chosen = sleepers.reduce((best, n) => Math.abs((n - 1) * spacing - position) < Math.abs((best - 1) * spacing - position) ? n : best, sleepers[0]);
    }
    if (chosen !== undefined) {
      const layers = track.channels.filter((c) => c.name.startsWith("sleeper" + chosen + "_") && c.name.endsWith("_displacement"));
      chart(g, {
        title: "Sleeper " + chosen + " and its ballast layers", sub: impacts.length ? "the output sleeper nearest the first impact" : "",
        x: track.x.values, xLabel: timeLabel, yLabel: "displacement [mm]", sync: "time", bands: bands, marks: impacts,
        series: layers.map((c) => ({ label: c.name === "sleeper" + chosen + "_displacement" ? "sleeper" : c.name.replace("sleeper" + chosen + "_", "").replace("_displacement", "").replace("ballast", "ballast layer "),
          values: scaled(c.values, 1e3) })),
      });
    }
  }
}

// Contact (paper figs. 7-9) and the contact force, with the impact windows.
function contactSection(c) {
  const { s, h, pv, files, masses, impacts, bands, perBay, timeLabel, lossNote } = c;
  const contact = files.contact;
  if (contact) {
    const card = section("Wheel\u2013rail contact", "Penetration \u03b4 is the largest over the contact zone; negative: the smallest gap (no contact). Paper figs. 7\u20139. " + lossNote);
    const x = contact.x.values;
    const force = channelOf(contact, "contact_force");
    const g = grid(card);
    if (force) {
      chart(g, { title: "Contact force", x: x, xLabel: timeLabel, yLabel: "force [kN]", sync: "time", bands: bands, marks: impacts,
        series: [{ label: "contact force", values: scaled(force.values, 1e-3), color: "#d62728" }] });
    }
    const g2 = grid(card, 2);
    const pen = channelOf(contact, "penetration");
    if (pen) chart(g2, { title: "Penetration \u03b4(t)", sub: "fig. 7", x: x, xLabel: timeLabel, yLabel: "\u03b4 [\u00b5m]", sync: "time",
      bands: bands, marks: impacts, zeroLine: "y", series: [{ label: "\u03b4", values: scaled(pen.values, 1e6), color: "#1f77b4" }] });
    const rate = channelOf(contact, "penetration_rate");
    if (rate) chart(g2, { title: "Penetration rate d\u03b4/dt", sub: "fig. 8", x: x, xLabel: timeLabel, yLabel: "d\u03b4/dt [m/s]", sync: "time",
      bands: bands, marks: impacts, zeroLine: "y", series: [{ label: "d\u03b4/dt", values: rate.values, color: "#2ca02c" }] });
    const acc = channelOf(contact, "penetration_accel");
    if (acc) chart(g2, { title: "Penetration acceleration d\u00b2\u03b4/dt\u00b2", sub: "fig. 9", x: x, xLabel: timeLabel, yLabel: "d\u00b2\u03b4/dt\u00b2 [m/s\u00b2]", sync: "time",
      bands: bands, marks: impacts, zeroLine: "y", series: [{ label: "d\u00b2\u03b4/dt\u00b2", values: acc.values, color: "#9467bd" }] });
    const length = channelOf(contact, "contact_length");
    if (length) chart(g2, { title: "Contact length", x: x, xLabel: timeLabel, yLabel: "length [mm]", sync: "time",
      bands: bands, marks: impacts, series: [{ label: "contact length", values: scaled(length.values, 1e3), color: "#8c564b" }] });
    // Impact windows at full resolution.
    if ((D.windows || []).length) {
      card.appendChild(el("h3", { text: "Around each impact (full resolution)" }));
      const gw = grid(card, 2);
      for (const w of D.windows) {
        const c = w.files.contact;
        if (!c) continue;
        const f = channelOf(c, "contact_force"), p = channelOf(c, "penetration");
        const series = [];
        if (f) series.push({ label: "contact force [kN]", values: scaled(f.values, 1e-3), color: "#d62728" });
        if (p) series.push({ label: "\u03b4 [\u00b5m]", values: scaled(p.values, 1e6), color: "#1f77b4", scale: "y2" });
        chart(gw, { title: "Impact " + w.index + " at " + seconds(w.time), sub: "peak " + fmt(w.peak_force_N / 1e3) + " kN",
          x: c.x.values, xLabel: timeLabel, yLabel: "force [kN]", y2Label: "\u03b4 [\u00b5m]", bands: bands, marks: [w.time],
          zeroLine: "y2", zeroColor: "rgba(31,119,180,0.8)", series: series, height: 250,
          legendNote: "Dotted blue: \u03b4 = 0 (right axis); below it the wheel is off the rail." });
      }
    }
  }
}

// Load distribution (paper fig. 10).
function loadDistributionSection(c) {
  const { s, h, pv, files, masses, impacts, bands, perBay, timeLabel, lossNote } = c;
  const ld = D.load_distribution;
  if (ld && ld.snapshots && ld.snapshots.length) {
    const card = section("Load distribution q(x)", "Paper fig. 10. The snapshot of load_distribution.csv nearest each impact (snapshots every " +
      (pv("output.load_distribution_every") || "?") + " steps), and the static one. x: offset from the wheel centre.");
    chart(grid(card), {
      title: "Load distribution across the contact zone", x: scaled(ld.offsets, 1e3), xLabel: "offset from the wheel centre [mm]", xName: "offset [mm]",
      yLabel: "q [MN/m]",
      series: ld.snapshots.map((snap, i) => ({
        label: snap.kind === "impact" ? snap.label + " (t = " + fmt(snap.time, 5) + " s)" : snap.label,
        values: scaled(snap.q, 1e-6), color: snap.kind === "static" ? "#7f7f7f" : PALETTE[(i) % PALETTE.length], dash: snap.kind === "static" ? [6, 4] : undefined, width: 2,
      })), height: 280,
    });
  } else if (pv("contact.model") && pv("contact.model") !== "distributed") {
    section("Load distribution q(x)", "Not written: the contact model is '" + pv("contact.model") + "' (load_distribution.csv comes with the distributed contact).");
  }
}

// Vehicle masses (paper figs. 11 and 12).
function vehicleSection(c) {
  const { s, h, pv, files, masses, impacts, bands, perBay, timeLabel, lossNote } = c;
  const vehicle = files.vehicle;
  if (vehicle) {
    const card = section("Vehicle masses", "Vertical accelerations in g (9.81 m/s\u00b2). Paper figs. 11 (each mass, car body first) and 12 (comparison).");
    const order = masses.slice().reverse().filter((m) => channelOf(vehicle, m + "_accel"));
    const g = grid(card, 2);
    order.forEach((m, i) => {
      const c = channelOf(vehicle, m + "_accel");
      chart(g, { title: "Acceleration of the " + prettyName(m), sub: "fig. 11(" + "abcdefghij"[i] + "); max |a| " + fmt((s.accel_g || {})[m]) + " g",
        x: vehicle.x.values, xLabel: timeLabel, yLabel: "acceleration [g]", sync: "time", bands: bands, marks: impacts,
        series: [{ label: prettyName(m), values: scaled(c.values, 1 / G), color: PALETTE[(masses.indexOf(m)) % PALETTE.length] }], height: 230 });
    });
    card.appendChild(el("h3", { text: "Comparison of the masses (fig. 12)" }));
    const g2 = grid(card, 2);
    chart(g2, { title: "Accelerations of all masses", sub: "click a legend entry to hide a curve",
      x: vehicle.x.values, xLabel: timeLabel, yLabel: "acceleration [g]", sync: "time", bands: bands, marks: impacts,
      series: order.map((m) => ({ label: prettyName(m), values: scaled(channelOf(vehicle, m + "_accel").values, 1 / G), color: PALETTE[masses.indexOf(m) % PALETTE.length] })) });
    const peakNames = masses.filter((m) => (s.accel_g || {})[m] !== undefined);
    chart(g2, { title: "Maximum |acceleration| of each mass", sub: "logarithmic scale",
      x: peakNames.map((_, i) => i), categories: peakNames, xLabel: "mass (bottom up)", yLabel: "max |a| [g]", yLog: true, bars: true,
      series: [{ label: "max |a| [g]", values: peakNames.map((m) => s.accel_g[m]), color: "#1f77b4" }] });
    const disp = masses.filter((m) => channelOf(vehicle, m + "_displacement"));
    const fromStart = (values) => { const v0 = values.find((v) => v !== null) || 0; return values.map((v) => (v === null ? null : (v - v0) * 1e3)); };
    const statics = disp.map((m) => prettyName(m) + " " + fmt(channelOf(vehicle, m + "_displacement").values[0] * 1e3) + " mm").join(", ");
    chart(grid(card), { title: "Displacement of the vehicle masses from the static position", sub: "positive downwards; static: " + statics,
      x: vehicle.x.values, xLabel: timeLabel, yLabel: "displacement [mm]", sync: "time", bands: bands, marks: impacts,
      series: disp.map((m) => ({ label: prettyName(m), values: fromStart(channelOf(vehicle, m + "_displacement").values), color: PALETTE[masses.indexOf(m) % PALETTE.length] })) });
  }
}

// Wheel radius profile.
function wheelProfileSection(c) {
  const { s, h, pv, files, masses, impacts, bands, perBay, timeLabel, lossNote } = c;
  const wp = D.wheel_profile;
  if (wp && wp.theta) {
    const card = section("Wheel radius profile R_W(\u03b8)", "Exact and Fourier series (eq. 6, " + (pv("wheel.harmonics") || "?") +
      " harmonics), as the deviation from the nominal radius " + fmt(wp.nominal_radius * 1e3) + " mm. " +
      (wp.defect ? "Zoomed to the defect; double-click the chart for the full turn." : "No defect: the full turn."));
    let range = null;
    if (wp.defect) {
      const width = Math.max(wp.defect.to - wp.defect.from, 0.01);
      range = [wp.defect.from - 0.6 * width, wp.defect.to + 0.6 * width];
    }
    chart(grid(card), {
      title: "Wheel radius deviation R_W(\u03b8) \u2212 R_W0", x: wp.theta, xLabel: "wheel angle \u03b8 [rad]", xName: "\u03b8 [rad]", yLabel: "R_W \u2212 R_W0 [mm]",
      series: (wp.channels || []).map((c, i) => ({ label: c.name === "exact_radius" ? "exact" : c.name === "fourier_radius" ? "Fourier" : c.name,
        values: scaled(c.deviation, 1e3), color: i === 0 ? "#111111" : "#d62728", width: i === 0 ? 2 : 1.5, dash: i === 0 ? undefined : [6, 3] })),
      xRange: range, height: 300,
    });
  }
}

// The intervals [from, to] in contact of a support element from its transitions (summary.json).
function contactIntervals(e, end) {
  const events = e.closes_s.map((t) => [t, true]).concat(e.opens_s.map((t) => [t, false])).sort((a, b) => a[0] - b[0]);
  const out = [];
  let from = e.in_contact_at_start ? 0 : null;
  for (const [t, closes] of events) {
    if (!closes && from !== null) { out.push([from, t]); from = null; }
    if (closes && from === null) from = t;
  }
  if (from !== null) out.push([from, end]);
  return out;
}

// Nonlinear supports (docs/theory.md, "Nonlinear supports"): per element its force and the
// body above against the void, with the element's contact intervals shaded.
function supportSection(c) {
  const { s, files, timeLabel } = c;
  const events = s.support_events || [];
  const track = files.track;
  if (!events.length) return;
  const card = section("Nonlinear supports", "Per nonlinear element (summary.json, support_events; track.csv): shaded blue while in " +
    "contact, dashed lines where it closes or opens, from every time step. Displacements and compression positive downwards.");
  const times = (list) => list.length ? list.slice(0, 4).map((t) => fmt(t, 5)).join(", ") + (list.length > 4 ? " (+" + (list.length - 4) + ")" : "") : "–";
  card.appendChild(table(["sleeper", "element", "gap [mm]", "at t = 0", "closes [s]", "opens [s]", "peak force [kN]", "at [s]", "opening [mm]"],
    events.map((e) => ({ cells: [String(e.sleeper), e.element, fmt(e.gap_m * 1e3), e.in_contact_at_start ? "contact" : "open", times(e.closes_s), times(e.opens_s),
      fmt(e.max_force_N / 1e3), fmt(e.max_force_time_s, 5), e.one_sided ? fmt(e.min_opening_m * 1e3) + " to " + fmt(e.max_opening_m * 1e3) : "–"] })),
    { numeric: [true, false, true, false, true, true, true, true, false] }));
  if (!track) return;
  const x = track.x.values;
  const end = x[x.length - 1];
  const below = { pad: null, subgrade: "ground" };
  for (const e of events) {
    const name = "sleeper" + e.sleeper + "_" + e.element;
    const force = channelOf(track, name + "_support_force"), compression = channelOf(track, name + "_support_compression");
    if (!force && !compression) continue;
    const bands = contactIntervals(e, end), marks = e.closes_s.concat(e.opens_s).slice(0, 200);
    const what = "sleeper " + e.sleeper + ", " + e.element + (e.gap_m > 0 ? " (gap " + fmt(e.gap_m * 1e3) + " mm)" : "");
    const g = grid(card, 2);
    if (force) chart(g, { title: "Support force, " + what, sub: "peak " + fmt(e.max_force_N / 1e3) + " kN at " + seconds(e.max_force_time_s),
      x: x, xLabel: timeLabel, yLabel: "force [kN]", sync: "time", bands: bands, bandFill: CONTACT_FILL, marks: marks, zeroLine: "y",
      series: [{ label: "force N (compressive +)", values: scaled(force.values, 1e-3), color: "#d62728" }], height: 250 });
    // The body above against the one below plus the gap (they meet in contact); else d against the gap.
    const layer = /^ballast(\d+)$/.exec(e.element);
    const aboveName = e.element === "pad" ? null : (layer && layer[1] !== "1" ? "sleeper" + e.sleeper + "_ballast" + (layer[1] - 1) : "sleeper" + e.sleeper);
    const belowName = layer ? "sleeper" + e.sleeper + "_ballast" + layer[1] : below[e.element];
    const above = aboveName ? channelOf(track, aboveName + "_displacement") : null;
    const lower = belowName === "ground" ? { values: x.map(() => 0) } : belowName ? channelOf(track, belowName + "_displacement") : null;
    const prettyBody = (n) => n === "ground" ? "ground" : n.replace("sleeper" + e.sleeper + "_", "").replace("ballast", "ballast layer ").replace(/^sleeper\d+$/, "sleeper " + e.sleeper);
    if (above && lower) {
      const title = prettyBody(aboveName);
      chart(g, { title: title.charAt(0).toUpperCase() + title.slice(1) + " against the void", sub: "contact where the curves meet",
        x: x, xLabel: timeLabel, yLabel: "displacement [mm]", sync: "time", bands: bands, bandFill: CONTACT_FILL, marks: marks,
        series: [{ label: prettyBody(aboveName), values: scaled(above.values, 1e3), color: "#1f77b4" },
          { label: prettyBody(belowName) + " + gap (the void's floor)", values: lower.values.map((v) => v === null ? null : (v + e.gap_m) * 1e3), color: "#7f7f7f", dash: [6, 3] }], height: 250 });
    } else if (compression) {
      chart(g, { title: "Compression against the gap, " + what, sub: "contact where d reaches the gap",
        x: x, xLabel: timeLabel, yLabel: "compression d [mm]", sync: "time", bands: bands, bandFill: CONTACT_FILL, marks: marks,
        series: [{ label: "d = u above − u below", values: scaled(compression.values, 1e3), color: "#1f77b4" },
          { label: "gap", values: x.map(() => e.gap_m * 1e3), color: "#7f7f7f", dash: [6, 3] }], height: 250 });
    }
  }
}

function buildSimulation() {
  const c = simulationContext();
  simulationHeader(c);
  railSection(c);
  trackSection(c);
  supportSection(c);
  contactSection(c);
  loadDistributionSection(c);
  vehicleSection(c);
  wheelProfileSection(c);
  explorer(c.files);
}

// One chart of any channel of any time-history file, chosen from a list.
function explorer(files) {
  const names = Object.keys(files);
  if (!names.length) return;
  const card = section("All channels", "Every channel of the run's time-history CSV files (min/max decimated for display). Pick one to plot.");
  const select = el("select", { id: "channel-select", "aria-label": "channel" });
  let count = 0;
  for (const file of names) {
    const group = el("optgroup", { label: files[file].file });
    files[file].channels.forEach((c, i) => {
      group.appendChild(el("option", { value: file + ":" + i, text: c.name + (c.unit ? " [" + c.unit + "]" : "") }));
      count++;
    });
    select.appendChild(group);
  }
  const stats = el("span", { class: "note" });
  card.appendChild(el("div", { class: "controls" }, el("label", { for: "channel-select", text: "Channel (" + count + "):" }), select, stats));
  const host = grid(card);
  let current = null;
  const show = () => {
    const [file, i] = select.value.split(":");
    const g = files[file], c = g.channels[Number(i)];
    const factor = c.unit === "m" ? 1e3 : c.unit === "N" ? 1e-3 : 1;
    const unit = c.unit === "m" ? "mm" : c.unit === "N" ? "kN" : c.unit;
    stats.textContent = "min " + fmt(c.min * factor, 5) + " at " + fmt(c.at_min, 5) + " s; max " + fmt(c.max * factor, 5) + " at " + fmt(c.at_max, 5) + " s" + (unitText(unit) ? " (" + unitText(unit) + ")" : "") + "; " + g.rows + " rows in " + g.file;
    const spec = { title: c.name, sub: g.file, x: g.x.values, xLabel: withUnit(g.x.name, g.x.unit), yLabel: withUnit(prettyName(c.name), unit),
      sync: "time", series: [{ label: c.name, values: scaled(c.values, factor), color: "#1f77b4" }],
      bands: ((D.summary || {}).contact_loss || []).map((l) => [l.start_s, l.end_s]), marks: ((D.summary || {}).impacts || []).map((e) => e.time_s) };
    if (current) {
      // Replace the chart in place (it stays counted once).
      const index = charts.indexOf(current);
      current.u.destroy();
      current.figure.remove();
      charts.splice(index, 1);
      chartsDrawn -= current.drawn ? 1 : 0;
    }
    current = chart(host, spec);
  };
  select.addEventListener("change", show);
  show();
}
