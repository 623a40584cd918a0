// wheeltrack report: builds the page from the data blob (#report-data) with uPlot charts.
// The C++ side (src/report/report.cc) writes the data; this file decides what is shown.
// When every chart has drawn, <html> gets data-report-status="ready" and data-charts-drawn;
// errors go to #report-errors (see template.html). docs/report.md describes the sections.
(function () {
  "use strict";

  const D = JSON.parse(document.getElementById("report-data").textContent);
  const root = document.getElementById("report");
  const G = 9.81; // accel_g in summary.json is defined with 9.81 m/s^2
  const PALETTE = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2",
                   "#17becf", "#7f7f7f", "#bcbd22"];
  const LOSS_FILL = "rgba(214, 39, 40, 0.16)";
  const MARK_STROKE = "rgba(90, 90, 90, 0.75)";

  // ---- DOM and text helpers ------------------------------------------------------------------

  function el(tag, attrs, ...children) {
    const node = document.createElement(tag);
    for (const [key, value] of Object.entries(attrs || {})) {
      if (value === null || value === undefined || value === false) continue;
      if (key === "class") node.className = value;
      else if (key === "text") node.textContent = value;
      else node.setAttribute(key, value === true ? "" : value);
    }
    for (const child of children.flat(Infinity)) {
      if (child === null || child === undefined || child === false) continue;
      node.appendChild(typeof child === "string" || typeof child === "number"
        ? document.createTextNode(String(child)) : child);
    }
    return node;
  }

  const SUPERSCRIPT = { "-": "\u207b", "0": "\u2070", "1": "\u00b9", "2": "\u00b2", "3": "\u00b3",
    "4": "\u2074", "5": "\u2075", "6": "\u2076", "7": "\u2077", "8": "\u2078", "9": "\u2079" };

  function trimZeros(text) {
    return text.indexOf(".") < 0 ? text : text.replace(/0+$/, "").replace(/\.$/, "");
  }

  // A number for people: 4 significant digits, "1.4×10⁸" outside [1e-3, 1e6).
  function fmt(value, digits) {
    digits = digits || 4;
    if (value === null || value === undefined || typeof value !== "number" || !isFinite(value)) return "\u2013";
    if (value === 0) return "0";
    const a = Math.abs(value);
    if (Number.isInteger(value) && a < 1e6) return String(value);
    if (a >= 1e-3 && a < 1e6) {
      const text = value.toPrecision(digits);
      return text.indexOf("e") >= 0 ? String(Number(text)) : trimZeros(text);
    }
    let exponent = Math.floor(Math.log10(a));
    let mantissa = Number((value / Math.pow(10, exponent)).toPrecision(digits));
    if (Math.abs(mantissa) >= 10) { mantissa /= 10; exponent += 1; }
    const m = trimZeros(mantissa.toPrecision(digits));
    const e = String(exponent).split("").map((c) => SUPERSCRIPT[c]).join("");
    return (m === "1" ? "" : m === "-1" ? "-" : m + "\u00d7") + "10" + e;
  }

  // Units as written in the CSV headers and the schema, for display.
  function unitText(unit) {
    if (!unit || unit === "-") return "";
    return unit.replace(/\^(-?\d+)/g, (_, p) => p.split("").map((c) => SUPERSCRIPT[c]).join(""))
      .replace(/ /g, "\u00b7").replace(/\bu([mms])\b/g, "\u00b5$1");
  }
  function withUnit(label, unit) {
    const u = unitText(unit);
    return u ? label + " [" + u + "]" : label;
  }
  function valueText(value, unit) {
    if (Array.isArray(value)) return "[" + value.map((v) => valueText(v, "")).join(", ") + "]" + (unitText(unit) ? " " + unitText(unit) : "");
    if (typeof value === "number") return fmt(value, 6) + (unitText(unit) ? " " + unitText(unit) : "");
    if (typeof value === "boolean") return value ? "true" : "false";
    if (value === null || value === undefined) return "\u2013";
    return String(value);
  }
  function seconds(value) { return fmt(value, 5) + " s"; }
  function prettyName(name) { return String(name).replace(/_/g, " "); }

  const sectionIds = {};
  function section(title, note) {
    let id = title.toLowerCase().replace(/[^a-z0-9]+/g, "-").replace(/^-|-$/g, "") || "section";
    if (sectionIds[id]) id += "-" + (++sectionIds[id]);
    else sectionIds[id] = 1;
    const card = el("section", { class: "card", id: id }, el("h2", { text: title }));
    if (note) card.appendChild(el("p", { class: "note", text: note }));
    root.appendChild(card);
    return card;
  }

  function table(headers, rows, options) {
    options = options || {};
    const head = el("tr", {}, headers.map((h, i) =>
      el("th", { class: options.numeric && options.numeric[i] ? "num" : null, text: h })));
    const body = rows.map((row) => el("tr", { class: row.className || null },
      row.cells.map((cell, i) => {
        const cls = [options.numeric && options.numeric[i] ? "num" : "", options.doc === i ? "doc" : ""].join(" ").trim();
        return el("td", { class: cls || null, colspan: row.colspan && i === 0 ? row.colspan : null },
          cell instanceof Node ? cell : String(cell));
      })));
    return el("div", { class: "scroll" }, el("table", { class: "data" }, el("thead", {}, head), el("tbody", {}, body)));
  }

  function figures(items) {
    return el("div", { class: "figures" }, items.map((item) => el("div", { class: "figure" },
      el("div", { class: "label", text: item.label }),
      el("div", { class: "value", text: item.value }),
      item.extra ? el("div", { class: "extra", text: item.extra }) : null)));
  }

  function meta(pairs) {
    return el("dl", { class: "meta" }, pairs.filter((p) => p && p[1] !== undefined && p[1] !== "").map(
      ([k, v]) => [el("dt", { text: k }), el("dd", {}, v instanceof Node ? v : String(v))]));
  }

  function tag(text, kind) { return el("span", { class: "tag " + kind, text: text }); }

  // ---- charts ----------------------------------------------------------------------------------

  const charts = [];
  let chartsDrawn = 0;
  let pageBuilt = false;

  function markReady() {
    if (!pageBuilt || chartsDrawn < charts.length) return;
    const html = document.documentElement;
    html.setAttribute("data-charts", String(charts.length));
    html.setAttribute("data-charts-drawn", String(chartsDrawn));
    html.setAttribute("data-report-status", "ready");
  }

  // Width of the y axis from its longest tick label (uPlot's own recipe).
  function axisSize(self, values, axisIdx, cycleNum) {
    const axis = self.axes[axisIdx];
    if (cycleNum > 1) return axis._size;
    let size = axis.ticks.size + axis.gap;
    const longest = (values || []).reduce((acc, v) => (String(v).length > acc.length ? String(v) : acc), "");
    if (longest !== "") {
      self.ctx.font = axis.font[0];
      size += self.ctx.measureText(longest).width / devicePixelRatio;
    }
    return Math.ceil(size) + 4;
  }

  function scaled(values, factor) {
    const out = new Array(values.length);
    for (let i = 0; i < values.length; i++) out[i] = values[i] === null ? null : values[i] * factor;
    return out;
  }

  // Shaded intervals (contact loss), dashed marks (impacts) and a zero line, under the series.
  function annotate(spec) {
    return (u) => {
      const ctx = u.ctx;
      const { left, top, width, height } = u.bbox;
      ctx.save();
      ctx.beginPath();
      ctx.rect(left, top, width, height);
      ctx.clip();
      for (const [a, b] of spec.bands || []) {
        let x0 = u.valToPos(a, "x", true), x1 = u.valToPos(b, "x", true);
        if (x1 - x0 < 2 * devicePixelRatio) { const mid = (x0 + x1) / 2; x0 = mid - devicePixelRatio; x1 = mid + devicePixelRatio; }
        ctx.fillStyle = LOSS_FILL;
        ctx.fillRect(x0, top, x1 - x0, height);
      }
      ctx.setLineDash([5 * devicePixelRatio, 4 * devicePixelRatio]);
      ctx.lineWidth = devicePixelRatio;
      ctx.strokeStyle = MARK_STROKE;
      for (const t of spec.marks || []) {
        const x = Math.round(u.valToPos(t, "x", true)) + 0.5;
        ctx.beginPath();
        ctx.moveTo(x, top);
        ctx.lineTo(x, top + height);
        ctx.stroke();
      }
      if (spec.zeroLine) {
        const scale = u.scales[spec.zeroLine];
        if (scale && scale.min < 0 && scale.max > 0) {
          const y = Math.round(u.valToPos(0, spec.zeroLine, true)) + 0.5;
          ctx.setLineDash(spec.zeroLine === "y" ? [] : [2 * devicePixelRatio, 3 * devicePixelRatio]);
          ctx.strokeStyle = spec.zeroColor || "rgba(0,0,0,0.45)";
          ctx.beginPath();
          ctx.moveTo(left, y);
          ctx.lineTo(left + width, y);
          ctx.stroke();
        }
      }
      ctx.restore();
    };
  }

  // spec: title, sub, x, xLabel, yLabel, y2Label, series [{label, values, color, width, dash,
  // show, scale, points}], bands, marks, zeroLine, xRange (initial zoom), yLog, bars,
  // categories, height, sync, legendNote.
  function chart(container, spec) {
    const caption = el("figcaption", {}, spec.title, spec.sub ? el("span", { class: "sub", text: spec.sub }) : null);
    const plot = el("div", { class: "plot" });
    const figure = el("figure", { class: "chart" }, caption, plot);
    container.appendChild(figure);
    const font = "12px system-ui, -apple-system, 'Segoe UI', Roboto, Arial, 'DejaVu Sans', sans-serif";
    const labelFont = "bold 12px system-ui, -apple-system, 'Segoe UI', Roboto, Arial, 'DejaVu Sans', sans-serif";
    const axisCommon = { font: font, labelFont: labelFont, labelSize: 18, stroke: "#333",
      grid: { stroke: "rgba(0,0,0,0.08)", width: 1 }, ticks: { stroke: "rgba(0,0,0,0.25)", width: 1, size: 5 } };
    const categories = spec.categories;
    const xAxis = Object.assign({}, axisCommon, { label: spec.xLabel, size: categories ? 44 : 42 });
    if (categories) {
      xAxis.splits = () => categories.map((_, i) => i);
      xAxis.values = (u, splits) => splits.map((i) => categories[i] !== undefined ? prettyName(categories[i]) : "");
      xAxis.grid = { show: false };
    }
    const yAxis = Object.assign({}, axisCommon, { scale: "y", label: spec.yLabel, size: axisSize });
    if (spec.integerY) yAxis.incrs = [1, 2, 5, 10, 20, 50, 100, 200, 500, 1000];
    // Log scales: grid lines and labels at the decades only.
    if (spec.yLog) {
      yAxis.splits = (u, axisIdx, min, max) => {
        const out = [];
        for (let e = Math.floor(Math.log10(min)); e <= Math.ceil(Math.log10(max)); e++) {
          const v = Math.pow(10, e);
          if (v >= min * 0.999 && v <= max * 1.001) out.push(v);
        }
        return out;
      };
    }
    const axes = [xAxis, yAxis];
    const scales = { x: { time: false }, y: { auto: true } };
    if (spec.yLog) scales.y = { distr: 3, log: 10 };
    if (categories) scales.x.range = () => [-0.5, categories.length - 0.5];
    if (spec.y2Label) {
      axes.push(Object.assign({}, axisCommon, { scale: "y2", label: spec.y2Label, side: 1, size: axisSize,
        grid: { show: false } }));
      scales.y2 = { auto: true };
    }
    const series = [{ label: spec.xName || spec.xLabel, value: (u, v) => (v === null || v === undefined ? "\u2013" : fmt(v, 6)) }];
    spec.series.forEach((s, i) => {
      const entry = {
        label: s.label,
        stroke: s.color || PALETTE[i % PALETTE.length],
        width: s.width || 1.5,
        scale: s.scale || "y",
        show: s.show !== false,
        spanGaps: false,
        value: (u, v) => (v === null || v === undefined ? "\u2013" : fmt(v, 5)),
        points: s.points ? { show: true, size: 7, fill: s.color || PALETTE[i % PALETTE.length] } : { show: false },
      };
      if (s.dash) entry.dash = s.dash;
      if (spec.bars) {
        entry.paths = uPlot.paths.bars({ size: [0.6, 90] });
        entry.fill = (s.color || PALETTE[i % PALETTE.length]) + "cc";
        entry.points = { show: false };
      }
      series.push(entry);
    });
    const data = [spec.x].concat(spec.series.map((s) => s.values));
    const record = { figure: figure, plot: plot, height: spec.height || 260, drawn: false };
    const opts = {
      width: Math.max(320, plot.clientWidth || container.clientWidth || 900),
      height: record.height,
      scales: scales,
      axes: axes,
      series: series,
      legend: { live: !spec.bars },
      cursor: spec.bars ? { show: false, drag: { x: false, y: false } }
        : { drag: { x: true, y: false }, sync: spec.sync ? { key: spec.sync } : undefined },
      focus: { alpha: 0.35 },
      hooks: {
        drawClear: [annotate(spec)],
        draw: [() => {
          if (record.drawn) return;
          record.drawn = true;
          chartsDrawn += 1;
          markReady();
        }],
      },
    };
    try {
      record.u = new uPlot(opts, data, plot);
    } catch (e) {
      window.reportRecordError("chart '" + spec.title + "': " + (e && e.message ? e.message : e));
      throw e;
    }
    charts.push(record);
    if (spec.xRange) record.u.setScale("x", { min: spec.xRange[0], max: spec.xRange[1] });
    if (spec.legendNote) figure.appendChild(el("div", { class: "note", text: spec.legendNote }));
    return record;
  }

  let resizeTimer = null;
  window.addEventListener("resize", () => {
    clearTimeout(resizeTimer);
    resizeTimer = setTimeout(() => {
      for (const c of charts)
        if (c.u && c.plot.clientWidth > 0) c.u.setSize({ width: c.plot.clientWidth, height: c.height });
    }, 150);
  });

  function grid(container, columns) {
    const g = el("div", { class: columns === 2 ? "charts two" : "charts" });
    container.appendChild(g);
    return g;
  }

  // ---- shared pieces ---------------------------------------------------------------------------

  function parameterLookup(parameters) {
    const map = {};
    for (const f of (parameters && parameters.fields) || []) map[f.key] = f;
    return map;
  }

  // The case table: section rows, key, value with unit, meaning.
  function parameterTable(parameters, title) {
    const wrap = el("div", {});
    const rows = [];
    let current = null;
    for (const f of parameters.fields || []) {
      if (f.value === null || f.value === undefined) continue;
      const sectionName = f.section || "";
      if (sectionName !== current) {
        current = sectionName;
        rows.push({ className: "section", colspan: 4, cells: [sectionName ? "[" + sectionName + "]" : "top level"] });
      }
      const shortKey = f.section ? f.key.slice(f.section.length + 1) : f.key;
      rows.push({ cells: [el("code", { text: shortKey }), valueText(f.value, ""), unitText(f.unit), f.doc] });
    }
    for (const array of parameters.table_arrays || []) {
      array.entries.forEach((entry, i) => {
        rows.push({ className: "section", colspan: 4, cells: ["[[" + array.key + "]] #" + (i + 1)] });
        for (const item of entry)
          rows.push({ cells: [el("code", { text: item.key }), valueText(item.value, ""), unitText(item.unit), item.doc] });
      });
    }
    const t = table(["key", "value", "unit", "meaning"], rows, { doc: 3 });  // section rows span all
    const shown = (parameters.fields || []).filter((f) => f.value !== null && f.value !== undefined).length;
    wrap.appendChild(el("details", { class: "parameters" },
      el("summary", { text: (title || "Case parameters") + ": " + shown + " keys from " + parameters.file }),
      el("p", { class: "note", text: "Every input after defaults and overrides; units from the case schema (docs/config-reference.md)." }),
      t));
    return wrap;
  }

  // Key results of a run summary (summary.json, or a calibration's fitted_summary).
  function keyResults(container, s, masses) {
    const stat = s.static || {}, peak = s.peak || {};
    const impacts = s.impacts || [], losses = s.contact_loss || [];
    const lossTotal = losses.reduce((acc, l) => acc + (l.end_s - l.start_s), 0);
    const accel = s.accel_g || {};
    // Bottom up as in the case (vehicle.names), else by decreasing acceleration.
    const names = masses && masses.length ? masses.filter((m) => m in accel)
      : Object.keys(accel).sort((a, b) => accel[b] - accel[a]);
    const bottom = names.length ? names[0] : null;
    container.appendChild(figures([
      { label: "Static wheel load", value: fmt(stat.wheel_load_N / 1e3) + " kN" },
      { label: "Static penetration", value: fmt(stat.penetration_m * 1e6) + " \u00b5m" },
      { label: "Static rail deflection", value: fmt(stat.rail_deflection_m * 1e3) + " mm" },
      { label: "Peak contact force", value: fmt(peak.contact_force_N / 1e3) + " kN",
        extra: "at " + seconds(peak.time_s) + ", " + fmt(peak.impact_force_ratio, 3) + " \u00d7 static" },
      { label: "Impacts", value: String(impacts.length),
        extra: impacts.length ? "first at " + seconds(impacts[0].time_s) : "none" },
      { label: "Contact loss", value: fmt(lossTotal * 1e3, 3) + " ms",
        extra: losses.length + " interval" + (losses.length === 1 ? "" : "s") },
      bottom ? { label: "Max |acceleration|, " + prettyName(bottom), value: fmt(accel[bottom]) + " g",
        extra: s.accel_time_s && s.accel_time_s[bottom] !== undefined ? "at " + seconds(s.accel_time_s[bottom]) : "" } : null,
    ].filter(Boolean)));
    const tables = el("div", { class: "tables" });
    container.appendChild(tables);
    const impactRows = impacts.map((e, i) => ({ cells: [String(i + 1), fmt(e.time_s, 5), fmt(e.peak_force_N / 1e3),
      fmt(e.peak_force_N / stat.wheel_load_N, 3), e.landing_s !== undefined ? fmt(e.landing_s, 5) : "\u2013"] }));
    tables.appendChild(el("div", {}, el("h3", { text: "Impacts" }), impactRows.length
      ? table(["#", "time [s]", "peak [kN]", "\u00d7 static", "landing [s]"], impactRows, { numeric: [true, true, true, true, true] })
      : el("p", { class: "note", text: "No impact." })));
    const lossRows = losses.map((l, i) => ({ cells: [String(i + 1), fmt(l.start_s, 5), fmt(l.end_s, 5), fmt((l.end_s - l.start_s) * 1e3, 4)] }));
    tables.appendChild(el("div", {}, el("h3", { text: "Contact-loss intervals" }), lossRows.length
      ? table(["#", "start [s]", "end [s]", "duration [ms]"], lossRows, { numeric: [true, true, true, true] })
      : el("p", { class: "note", text: "The wheel never lost contact." })));
    const accelRows = names.map((m) => ({ cells: [prettyName(m), fmt(accel[m]), fmt(accel[m] * G),
      s.accel_time_s && s.accel_time_s[m] !== undefined ? fmt(s.accel_time_s[m], 5) : "\u2013"] }));
    tables.appendChild(el("div", {}, el("h3", { text: "Accelerations of the vehicle masses" }),
      table(["mass", "max |a| [g]", "max |a| [m/s\u00b2]", "at [s]"], accelRows, { numeric: [false, true, true, true] })));
  }

  function footer() {
    const h = D.header;
    root.appendChild(el("footer", {}, "Generated by wheeltrack " + h.wheeltrack_version + " on " + h.generated_at +
      ". Charts: uPlot " + h.uplot_version + " (MIT licence). Drag across a chart to zoom, double-click to reset; " +
      "click a legend entry to hide or show its curve. Time histories are min/max decimated to " + h.buckets +
      " buckets (every peak kept); the CSV files hold the full resolution."));
  }

  // ---- simulation ------------------------------------------------------------------------------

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

  function channelOf(group, name) {
    return group ? group.channels.find((c) => c.name === name) : undefined;
  }

  function buildSimulation() {
    const s = D.summary, h = D.header;
    const P = parameterLookup(D.parameters);
    const pv = (key) => (P[key] ? P[key].value : undefined);
    const files = D.files || {};
    const masses = pv("vehicle.names") || Object.keys(s.accel_g || {});
    const impacts = (s.impacts || []).map((e) => e.time_s);
    const bands = (s.contact_loss || []).map((l) => [l.start_s, l.end_s]);
    const perBay = pv("track.elements_per_bay");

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

    const timeLabel = "time [s]";
    const lossNote = bands.length ? "Shaded: contact loss; dashed lines: impacts." : impacts.length ? "Dashed lines: impacts." : "";

    // Rail (paper figs. 5 and 6).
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

    // Sleepers and ballast.
    const track = files.track;
    if (track) {
      const card = section("Sleepers and ballast", "Displacements are positive downwards.");
      const sleepers = [];
      for (const c of track.channels) {
        const m = /^sleeper(\d+)_displacement$/.exec(c.name);
        if (m) sleepers.push(Number(m[1]));
      }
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
        const layers = track.channels.filter((c) => c.name.startsWith("sleeper" + chosen + "_"));
        chart(g, {
          title: "Sleeper " + chosen + " and its ballast layers", sub: impacts.length ? "the output sleeper nearest the first impact" : "",
          x: track.x.values, xLabel: timeLabel, yLabel: "displacement [mm]", sync: "time", bands: bands, marks: impacts,
          series: layers.map((c) => ({ label: c.name === "sleeper" + chosen + "_displacement" ? "sleeper" : c.name.replace("sleeper" + chosen + "_", "").replace("_displacement", "").replace("ballast", "ballast layer "),
            values: scaled(c.values, 1e3) })),
        });
      }
    }

    // Contact (paper figs. 7-9) and the contact force.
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

    // Load distribution (paper fig. 10).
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

    // Vehicle masses (paper figs. 11 and 12).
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

    // Wheel radius profile.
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

    explorer(files);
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

  // ---- sweep -----------------------------------------------------------------------------------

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

  // ---- calibration -----------------------------------------------------------------------------

  function heatColor(r) {
    // -1 blue, 0 white, +1 red
    const t = Math.max(-1, Math.min(1, r));
    const from = [255, 255, 255], to = t >= 0 ? [196, 60, 44] : [44, 98, 176];
    const a = Math.abs(t);
    const c = from.map((f, i) => Math.round(f + (to[i] - f) * a));
    return "rgb(" + c.join(",") + ")";
  }

  function buildCalibration() {
    const R = D.result, h = D.header;
    const params = R.parameters || [];
    const head = el("section", { class: "card" });
    root.appendChild(head);
    head.appendChild(el("h1", { text: R.name || h.folder_name }));
    head.appendChild(el("p", { class: "subtitle", text: "Calibration report \u00b7 wheeltrack " + h.wheeltrack_version }));
    head.appendChild(meta([
      ["Result", el("span", {}, R.success ? tag("converged", "ok") : tag("not converged", "bad"), " ", R.termination || "")],
      ["Method", R.method],
      ["Cost", fmt(R.cost, 6) + " (half the sum of squared residuals; " + R.residuals + " residuals)"],
      ["s\u00b2", R.s2 !== undefined ? fmt(R.s2, 4) + " (residual variance factor; ~1 when the noise levels are right)" : undefined],
      ["Condition number", R.condition_number !== undefined ? fmt(R.condition_number, 4) : undefined],
      ["Residual lag-1 autocorrelation", R.residual_lag1_autocorrelation !== undefined ? fmt(R.residual_lag1_autocorrelation, 3) : undefined],
      ["Iterations", R.iterations],
      ["Simulations", R.evaluations + " (" + R.failures + " failed)"],
      ["Starts", (R.starts || []).length],
      ["Wall time", fmt(R.wall_time_s, 4) + " s"],
      ["Result folder", el("code", { text: h.folder })],
      ["Run finished", h.run_at],
      ["Report generated", h.generated_at],
    ]));

    // Warnings.
    const warnings = R.warnings || [];
    const wcard = section("Identifiability warnings");
    if (warnings.length) wcard.appendChild(el("ul", { class: "warnings" }, warnings.map((w) => el("li", { text: w }))));
    else wcard.appendChild(el("p", { class: "note", text: "None: every parameter is well determined, no pair is inseparable, none is at a bound." }));

    // Parameters.
    const pcard = section("Parameters", "Values in physical units; the standard error is from the Jacobian at the fit (delta method). Sensitivity: RMS residual change per 1 % change.");
    const prow = (p) => {
      const u = unitText(p.unit);
      const status = [p.well_determined ? tag("well determined", "ok") : tag("poorly determined", "warn"), p.at_bound ? tag("at a bound", "bad") : null];
      return { cells: [el("code", { text: p.name }), u || "\u2013", p.scale, fmt(p.initial, 5), fmt(p.lower, 4), fmt(p.upper, 4),
        el("strong", { text: fmt(p.value, 6) }), p.standard_error !== undefined ? fmt(p.standard_error, 3) : "\u2013",
        p.relative_error !== undefined ? fmt(p.relative_error * 100, 3) + " %" : "\u2013", fmt(p.sensitivity, 3),
        p.prior ? fmt(p.prior.mean, 4) + " \u00b1 " + fmt(p.prior.sd, 3) : "\u2013", el("span", {}, status.filter(Boolean).map((t, i) => [i ? " " : "", t]))] };
    };
    pcard.appendChild(table(["parameter", "unit", "scale", "initial", "lower", "upper", "fitted", "std. error", "rel. error", "sensitivity", "prior", ""],
      params.map(prow), { numeric: [false, false, false, true, true, true, true, true, true, true, true, false] }));

    // Correlation heat map.
    const ccard = section("Correlation of the estimates", "Correlation matrix of the fitted parameters; |r| > 0.98 means the pair cannot be told apart.");
    if (R.correlation && R.correlation.length) {
      const names = params.map((p) => p.name);
      const rows = [el("tr", {}, el("th", {}), names.map((n, j) => el("th", { class: "col", title: n, text: String(j + 1) })))];
      R.correlation.forEach((row, i) => rows.push(el("tr", {}, el("th", { class: "row" }, el("code", { text: names[i] || "" }), " " + (i + 1)),
        row.map((r) => el("td", { style: "background:" + heatColor(r) + ";color:" + (Math.abs(r) > 0.6 ? "#fff" : "#111"), title: fmt(r, 4), text: r.toFixed(2) })))));
      ccard.appendChild(el("div", { class: "scroll" }, el("table", { class: "heat" }, el("tbody", {}, rows))));
      ccard.appendChild(el("div", { class: "heat-legend" }, "\u22121", el("span", { class: "bar" }), "+1"));
    } else {
      ccard.appendChild(el("p", { class: "note", text: "Not available (the Jacobian at the fit could not be computed)." }));
    }

    // Cost.
    const kcard = section("Cost", "The cost after each iteration of the best start, and the cost of every simulation in evaluations.csv (failed ones left out).");
    const g = grid(kcard, 2);
    const history = R.cost_history || [];
    if (history.length) {
      chart(g, { title: "Cost history", x: history.map((_, i) => i), xLabel: "iteration", yLabel: "cost", yLog: history.every((c) => c > 0),
        series: [{ label: "cost", values: history, color: "#1f77b4", points: true, width: 2 }] });
    }
    const ev = D.evaluations;
    if (ev && ev.index && ev.index.length) {
      const positive = ev.cost.every((c) => c === null || c > 0);
      const purposes = Array.from(new Set(ev.purpose));
      chart(g, { title: "Cost of every simulation", sub: ev.rows + " in evaluations.csv", x: ev.index, xLabel: "evaluation", yLabel: "cost", yLog: positive,
        series: purposes.map((p, i) => ({ label: p, values: ev.cost.map((c, k) => (ev.purpose[k] === p ? c : null)), color: PALETTE[i % PALETTE.length], points: true, width: 0 })) });
    }

    // Traces.
    for (const t of D.fitted || []) {
      const measured = channelOf(t, "measured"), simulated = channelOf(t, "simulated"), residual = channelOf(t, "residual");
      const unit = measured ? measured.unit : "";
      const tcard = section("Trace " + t.column, t.file + ": measured and simulated at the fit (the simulated trace low-pass filtered and resampled at the measured times, with the fitted offset and gain), and the residual in standard deviations. " + t.rows + " samples.");
      const tg = grid(tcard);
      const series = [];
      if (measured) series.push({ label: "measured", values: measured.values, color: "#9fb4cc", width: 3 });
      if (simulated) series.push({ label: "simulated (fit)", values: simulated.values, color: "#c0392b", width: 1.25 });
      chart(tg, { title: "Measured and simulated: " + t.column, x: t.x.values, xLabel: withUnit(t.x.name, t.x.unit), yLabel: withUnit(t.column, unit),
        series: series, sync: "trace-" + t.column, height: 280 });
      if (residual) {
        let rms = 0, n = 0;
        for (const v of residual.values) if (v !== null) { rms += v * v; n++; }
        chart(tg, { title: "Residual: " + t.column, sub: "(model \u2212 measured) / noise sd", x: t.x.values, xLabel: withUnit(t.x.name, t.x.unit),
          yLabel: "residual [sd]", zeroLine: "y", series: [{ label: "residual", values: residual.values, color: "#1f77b4", width: 1 }], sync: "trace-" + t.column, height: 200 });
      }
    }

    // The run at the fit.
    if (R.fitted_summary) {
      const P = parameterLookup(D.parameters);
      keyResults(section("Results at the fit", "The summary of the simulation with the fitted parameters (fitted_summary in calibration.json)."),
        R.fitted_summary, P["vehicle.names"] ? P["vehicle.names"].value : null);
    }

    // Failed evaluations.
    const fcard = section("Failed simulations", "Rows of evaluations.csv whose status is not ok.");
    if (ev && ev.failed && ev.failed.length) {
      fcard.appendChild(table(ev.columns, ev.failed.map((row) => ({ className: "failed", cells: row }))));
    } else {
      fcard.appendChild(el("p", { class: "note", text: ev ? "None: all " + ev.rows + " simulations ran." : "evaluations.csv is missing." }));
    }

    if (D.parameters) {
      const card = section("Fitted case");
      card.appendChild(parameterTable(D.parameters, "Case with the fitted values"));
    }
  }

  // Links to every section, at the end of the first card.
  function contents() {
    const cards = Array.from(root.querySelectorAll("section.card[id]"));
    if (!cards.length || !root.firstElementChild) return;
    const links = cards.map((c) => el("a", { href: "#" + c.id, text: c.querySelector("h2").textContent }));
    root.firstElementChild.appendChild(el("nav", { class: "contents" }, "Sections: ",
      links.map((a, i) => [i ? " \u00b7 " : "", a])));
  }

  // ---- build -----------------------------------------------------------------------------------

  try {
    const kind = D.header.kind;
    document.documentElement.setAttribute("data-report-kind", kind);
    if (kind === "simulation") buildSimulation();
    else if (kind === "sweep") buildSweep();
    else if (kind === "calibration") buildCalibration();
    else throw new Error("unknown report kind " + kind);
    contents();
    footer();
  } catch (e) {
    window.reportRecordError(e && e.stack ? e.stack : String(e));
  }
  pageBuilt = true;
  document.documentElement.setAttribute("data-charts", String(charts.length));
  markReady();
})();
