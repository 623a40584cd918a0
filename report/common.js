// wheeltrack report, the parts every report kind uses: the data blob, DOM and text helpers,
// the uPlot charts, the parameter table, the key results and the footer. The report's scripts
// are top-level functions in several files (common.js, simulation.js, sweep.js,
// calibration.js, main.js), concatenated in this order into one <script> by
// report/embed_assets.cmake; main.js builds the page.
// The C++ side (src/report/) writes the data; these files decide what is shown.
// When every chart has drawn, <html> gets data-report-status="ready" and data-charts-drawn;
// errors go to #report-errors (see template.html). docs/report.md describes the sections.
"use strict";

const D = JSON.parse(document.getElementById("report-data").textContent);
const root = document.getElementById("report");
const G = 9.81; // accel_g in summary.json is defined with 9.81 m/s^2
const PALETTE = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2",
                 "#17becf", "#7f7f7f", "#bcbd22"];
const LOSS_FILL = "rgba(214, 39, 40, 0.16)";
const MARK_STROKE = "rgba(90, 90, 90, 0.75)";
const CONTACT_FILL = "rgba(31, 119, 180, 0.14)";  // a support element in contact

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

// The decimals a tick spacing needs: 0.25 -> 2, 2.5 -> 1, 0.0005 -> 4, 200 -> 0 (at most 12).
function decimalsOf(incr) {
  if (!(incr > 0)) return 0;
  for (let d = 0; d < 12; d++) {
    const scaled = incr * Math.pow(10, d);
    if (Math.abs(scaled - Math.round(scaled)) < 1e-9 * Math.max(1, scaled)) return d;
  }
  return 12;
}

// Tick labels with as many decimals as the tick spacing needs (uPlot's default keeps at most
// three, so that 0.0008 and 0.0012 m both read "0.001"); very large or small values as fmt.
function tickValues(u, splits, axisIdx, space, incr) {
  return splits.map((v) => {
    if (v === null || v === undefined) return "";
    const a = Math.abs(v);
    const decimals = decimalsOf(incr);
    if (v === 0) return "0";
    if (a >= 1e6 || decimals > 6) return fmt(v, 3);
    const text = v.toFixed(decimals);
    return a >= 1000 ? Number(text).toLocaleString("en-US", { maximumFractionDigits: decimals }) : text;
  });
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
      ctx.fillStyle = spec.bandFill || LOSS_FILL;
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
// show, scale, points}], bands, bandFill (their colour, default LOSS_FILL), marks, zeroLine, xRange (initial zoom), xLog, yLog, bars,
// categories, height, sync, legendNote.
const CHART_FONT = "12px system-ui, -apple-system, 'Segoe UI', Roboto, Arial, 'DejaVu Sans', sans-serif";

function chart(container, spec) {
  const caption = el("figcaption", {}, spec.title, spec.sub ? el("span", { class: "sub", text: spec.sub }) : null);
  const plot = el("div", { class: "plot" });
  const figure = el("figure", { class: "chart" }, caption, plot);
  container.appendChild(figure);
  const font = CHART_FONT, labelFont = "bold " + CHART_FONT;
  const axisCommon = { font: font, labelFont: labelFont, labelSize: 18, stroke: "#333",
    grid: { stroke: "rgba(0,0,0,0.08)", width: 1 }, ticks: { stroke: "rgba(0,0,0,0.25)", width: 1, size: 5 } };
  const categories = spec.categories;
  const xAxis = Object.assign({}, axisCommon, { label: spec.xLabel, size: categories ? 44 : 42 });
  if (categories) {
    xAxis.splits = () => categories.map((_, i) => i);
    xAxis.values = (u, splits) => splits.map((i) => categories[i] !== undefined ? prettyName(categories[i]) : "");
    xAxis.grid = { show: false };
  }
  if (!categories) xAxis.values = tickValues;
  const yAxis = Object.assign({}, axisCommon, { scale: "y", label: spec.yLabel, size: axisSize, values: tickValues });
  if (spec.integerY) yAxis.incrs = [1, 2, 5, 10, 20, 50, 100, 200, 500, 1000];
  // Log scales: grid lines and labels at the decades only.
  const decades = (u, axisIdx, min, max) => {
    const out = [];
    for (let e = Math.floor(Math.log10(min)); e <= Math.ceil(Math.log10(max)); e++) {
      const v = Math.pow(10, e);
      if (v >= min * 0.999 && v <= max * 1.001) out.push(v);
    }
    return out;
  };
  const decadeLabels = (u, splits) => splits.map((v) => (v === null || v === undefined ? "" : fmt(v, 3)));
  if (spec.yLog) Object.assign(yAxis, { values: decadeLabels, splits: decades });
  if (spec.xLog) Object.assign(xAxis, { values: decadeLabels, splits: decades });
  const axes = [xAxis, yAxis];
  const scales = { x: { time: false }, y: { auto: true } };
  if (spec.yLog) scales.y = { distr: 3, log: 10 };
  if (spec.xLog) scales.x = { time: false, distr: 3, log: 10 };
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
    if (s.scatter) {
      entry.paths = () => null;  // dots only
    } else if (spec.bars) {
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

function channelOf(group, name) {
  return group ? group.channels.find((c) => c.name === name) : undefined;
}

// Links to every section, at the end of the first card.
function contents() {
  const cards = Array.from(root.querySelectorAll("section.card[id]"));
  if (!cards.length || !root.firstElementChild) return;
  const links = cards.map((c) => el("a", { href: "#" + c.id, text: c.querySelector("h2").textContent }));
  root.firstElementChild.appendChild(el("nav", { class: "contents" }, "Sections: ",
    links.map((a, i) => [i ? " \u00b7 " : "", a])));
}

