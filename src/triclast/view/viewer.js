// triclast view: step through a run, rebuilt in the page from its start and its event log.
//
// Every coordinate is an exact dyadic rational: a BigInt numerator over 2**S,
// S shared by the whole state and refined (every numerator doubled) when a
// drop or a split midpoint needs one more bit, as triclast.state does.  Floats
// appear only when a frame is drawn.  The frame at event i is the state
// *before* event i (the checker's convention); i = N is the final state.
//
// Test hooks: window.triclastView (event(), setEvent(i), coords(ids, run),
// canonical(run)), the URL fragment #event=N&ids=1,2|all&sel=ID, and the
// DOM elements #exact (JSON of the exact coordinates of the named
// triangles at the current event) and #status (data-* attributes).
"use strict";
(function () {
  const T0 = performance.now();
  const $ = (s) => document.querySelector(s);
  const DATA = JSON.parse(document.getElementById("triclast-data").textContent);
  const SVGNS = "http://www.w3.org/2000/svg";
  const DIRS = { D: [0n, -1n], L: [-1n, -1n], R: [1n, -1n] };
  const KIND = { r: "remove", D: "move", L: "move", R: "move", s: "rest", a: "add", b: "split", i: "iteration", p: "pass", l: "level", "?": "other" };

  // ------------------------------------------------------------ exact numbers
  function floorDiv(a, b) { // b > 0
    let q = a / b;
    if (a % b !== 0n && a < 0n) q -= 1n;
    return q;
  }
  function fracText(v, S) { // reduced "num/den", denominator always written (R20)
    if (v === 0n) return "0/1";
    let s = S;
    while (s > 0 && (v & 1n) === 0n) { v >>= 1n; s -= 1; }
    return v.toString() + "/" + (1n << BigInt(s)).toString();
  }
  function toFloat(v, S) { // display only
    if (S > 1000) { const k = S - 1000; return Number(v >> BigInt(k)) * Math.pow(2, -1000); }
    return Number(v) * Math.pow(2, -S);
  }
  function parseDrop(text) { // "num/den", den a power of two -> [BigInt num, exponent]
    const parts = String(text).split("/");
    const n = BigInt(parts[0]);
    const d = parts.length > 1 ? BigInt(parts[1]) : 1n;
    const e = d.toString(2).length - 1;
    if (d <= 0n || (1n << BigInt(e)) !== d) throw new Error("drop " + text + " is not dyadic");
    return [n, e];
  }
  function parseFrac(text) { // "num/den" (any den > 0) -> [BigInt num, BigInt den]
    const parts = String(text).split("/");
    return [BigInt(parts[0]), parts.length > 1 ? BigInt(parts[1]) : 1n];
  }
  function sameY(q, v, S) { return q[0] << BigInt(S) === v * q[1]; } // q = v / 2**S exactly
  function sameX(q, v, S, W) { // q = v / 2**S modulo W (R3 normalises x by multiples of W)
    const one = 1n << BigInt(S);
    return (q[0] * one - v * q[1]) % (BigInt(W) * q[1] * one) === 0n;
  }
  function legText(r) { // d = 2^(-r/2): exact for an even r, the power and its value for an odd one
    if (r % 2 === 0) return r === 0 ? "1" : "1/" + Math.pow(2, r / 2);
    return "2^(-" + r + "/2) \u2248 " + Math.pow(2, -r / 2).toPrecision(4);
  }
  function mk(id, r, c, S) { return { id: id, r: r, c: c, S: S, f: null }; }
  function floats(t) {
    if (t.f === null) t.f = t.c.map((v) => toFloat(v, t.S));
    return t.f;
  }
  function translate(c, dx, dy) { return [c[0] + dx, c[1] + dy, c[2] + dx, c[3] + dy, c[4] + dx, c[5] + dy]; }
  function normalise(c, Wsc) { // R3: 0 <= P.x < W
    const k = floorDiv(c[0], Wsc);
    return k === 0n ? c : translate(c, -k * Wsc, 0n);
  }
  function squareHalves(i, j, pattern, one) { // R5
    const x0 = BigInt(i) * one, y0 = BigInt(j) * one, x1 = x0 + one, y1 = y0 + one;
    if (pattern === "/") return [[x1, y0, x1, y1, x0, y0], [x0, y1, x0, y0, x1, y1]];
    return [[x0, y0, x1, y0, x0, y1], [x1, y1, x0, y1, x1, y0]];
  }

  // -------------------------------------------------------------- one run
  class Run {
    constructor(d, index) {
      this.index = index;
      this.label = d.label;
      this.name = d.name;
      this.W = d.width; this.H = d.height; this.pattern = d.pattern;
      this.notes = d.notes || [];
      const ev = d.events;
      this.k = ev.k;
      this.N = ev.k.length;
      this.id = ev.id;
      this.info = ev.info || {};
      this.drops = ev.drop.map(parseDrop);
      this.dropText = ev.drop;
      this.blk = ev.blocker || null;
      // what the log says each event made (P after a move, a split's children), checked against the replay
      this.pLog = ev.p ? ev.p.map((q) => q ? q.map(parseFrac) : null) : null;
      this.vLog = ev.vertices ? ev.vertices.map((q) => q ? q.map(parseFrac) : null) : null;
      this.consArr = ev.cons;
      this.kids = ev.kids;
      this.adds = ev.add;
      // per-event index into the arrays of its kind, and the pass each event belongs to
      const N = this.N;
      this.aux = new Int32Array(N);
      this.passBegin = new Int32Array(N + 1);
      let nm = 0, ns = 0, nb = 0, na = 0, begin = 0;
      this.bounds = []; // [event index, kind char] of iteration / pass / level events
      for (let i = 0; i < N; i++) {
        const k = this.k[i];
        this.passBegin[i] = begin;
        if (k === "D" || k === "L" || k === "R") this.aux[i] = nm++;
        else if (k === "s") this.aux[i] = ns++;
        else if (k === "b") this.aux[i] = nb++;
        else if (k === "a") this.aux[i] = na++;
        if (k === "i" || k === "p" || k === "l") { begin = i + 1; this.bounds.push([i, k]); }
      }
      this.passBegin[N] = begin;
      // the start
      const st = d.start;
      this.start = { S: st.scale, tris: new Map(), cons: new Map() };
      for (const row of st.triangles) {
        const c = row.slice(2).map((v) => BigInt(v));
        this.start.tris.set(row[0], mk(row[0], row[1], c, st.scale));
      }
      for (const key in (st.constraints || {})) this.start.cons.set(Number(key), st.constraints[key]);
      // the draws
      this.tape = d.tape ? this.decodeTape(d.tape) : null;
      this.checks = d.checks || [];
      this.kf = Math.max(64, Math.ceil(N * Math.max(1, this.start.tris.size) / 400000));
      this.build();
    }

    decodeTape(t) {
      const n = t.b.length;
      const ev = new Int32Array(n);
      let acc = 0;
      for (let j = 0; j < n; j++) { acc += t.e[j]; ev[j] = acc; }
      // fracture facts are stored only for fracture draws: index them
      const fx = new Int32Array(n).fill(-1);
      let m = 0;
      for (let j = 0; j < n; j++) if (t.p[j] === "f") fx[j] = m++;
      return { b: t.b, p: t.p, s: t.s, o: t.o, ev: ev, fx: fx, c: t.c, r: t.r, f: t.f, fk: t.fk, i0: t.i0 || 0, n: n,
        ld: t.ld || null };
    }

    // a load-paths run (docs/model.md R25): the loads at the start of each pass, as the pass's fracture draws give them.
    // passes: [[event of the pass's draws, first fracture draw, end]]; range: [smallest load > 0, largest]
    loadIndex() {
      if (this._loads !== undefined) return this._loads;
      const t = this.tape;
      if (!t || !t.ld) { this._loads = null; return null; }
      const passes = [];
      let lo = Infinity, hi = 0;
      for (let j = 0; j < t.n; j++) {
        if (t.p[j] !== "f") continue;
        const last = passes.length ? passes[passes.length - 1] : null;
        if (last && last[0] === t.ev[j] && last[2] === j) last[2] = j + 1;
        else passes.push([t.ev[j], j, j + 1]);
        const v = t.ld[t.fx[j]];
        if (v !== null && v > 0) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
      }
      this._loads = { passes: passes, range: [lo === Infinity ? 1 : lo, hi || 1], cache: null };
      return this._loads;
    }

    // {id: load} of the triangles present at the start of the pass under way at frame i (null: no pass yet)
    loadsAt(i) {
      const L = this.loadIndex();
      if (!L) return null;
      const ps = L.passes;
      let lo = 0, hi = ps.length;
      while (lo < hi) { const m = (lo + hi) >> 1; if (ps[m][0] <= i) lo = m + 1; else hi = m; }
      if (lo === 0) return null;
      const [e, a, b] = ps[lo - 1];
      if (L.cache && L.cache[0] === e) return L.cache[1];
      const t = this.tape;
      const m = new Map();
      for (let j = a; j < b; j++) m.set(t.s[j], t.ld[t.fx[j]]);
      L.cache = [e, m];
      return m;
    }

    copy(s) { return { S: s.S, tris: new Map(s.tris), cons: new Map(s.cons) }; }

    rescale(st, bits) {
      const b = BigInt(bits);
      const m = new Map();
      const S = st.S + bits;
      for (const [id, t] of st.tris) m.set(id, mk(id, t.r, t.c.map((v) => v << b), S));
      st.tris = m;
      st.S = S;
    }

    get(st, id, what) {
      const t = st.tris.get(id);
      if (t === undefined) throw new Error(what + " of triangle " + id + ", which does not exist");
      return t;
    }

    apply(st, i) {
      const k = this.k[i];
      const id = this.id[i];
      if (k === "r") {
        this.get(st, id, "remove");
        st.tris.delete(id); st.cons.delete(id);
      } else if (k === "D" || k === "L" || k === "R") {
        this.get(st, id, "move");
        const [n, e] = this.drops[this.aux[i]];
        if (e > st.S) this.rescale(st, e - st.S);
        const t = st.tris.get(id);
        const s = n << BigInt(st.S - e);
        const [ux, uy] = DIRS[k];
        const c = normalise(translate(t.c, ux * s, uy * s), BigInt(this.W) << BigInt(st.S));
        st.tris.set(id, mk(id, t.r, c, st.S));
      } else if (k === "s") {
        this.get(st, id, "rest");
        const a = 3 * this.aux[i];
        st.cons.set(id, this.consArr.slice(a, a + 3));
      } else if (k === "b") {
        let t = this.get(st, id, "split");
        let c = t.c;
        if (((c[2] + c[4]) & 1n) !== 0n || ((c[3] + c[5]) & 1n) !== 0n) { this.rescale(st, 1); t = st.tris.get(id); c = t.c; }
        const kids = this.children(c);
        const Wsc = BigInt(this.W) << BigInt(st.S);
        const a = 2 * this.aux[i];
        st.tris.delete(id); st.cons.delete(id);
        st.tris.set(this.kids[a], mk(this.kids[a], t.r + 1, normalise(kids[0], Wsc), st.S));
        st.tris.set(this.kids[a + 1], mk(this.kids[a + 1], t.r + 1, normalise(kids[1], Wsc), st.S));
      } else if (k === "a") {
        const ids = this.adds[this.aux[i]];
        const rows = this.newRow(st);
        if (ids.length !== rows.length) throw new Error("an added row has " + rows.length + " triangles, the log lists " + ids.length);
        for (let q = 0; q < ids.length; q++) {
          if (st.tris.has(ids[q])) throw new Error("added triangle " + ids[q] + " exists already");
          st.tris.set(ids[q], mk(ids[q], 0, rows[q], st.S));
        }
      }
    }

    children(c) { // R4 at the current scale (the caller made Q + R even)
      const mx = (c[2] + c[4]) >> 1n, my = (c[3] + c[5]) >> 1n;
      return [[mx, my, c[0], c[1], c[2], c[3]], [mx, my, c[4], c[5], c[0], c[1]]];
    }

    newRow(st) { // R12/R5: a fresh row of 2 W triangles in [0, W] x [H - 1, H]
      const one = 1n << BigInt(st.S);
      const Wsc = BigInt(this.W) * one;
      const out = [];
      for (let x = 0; x < this.W; x++) {
        const h = squareHalves(x, this.H - 1, this.pattern, one);
        out.push(normalise(h[0], Wsc), normalise(h[1], Wsc));
      }
      return out;
    }

    build() {
      // one pass over the log: keyframes, the events of each triangle, the states to verify
      const N = this.N;
      const want = new Map();
      for (const c of this.checks) { if (!want.has(c[0])) want.set(c[0], []); want.get(c[0]).push(c); }
      this.keyframes = [];
      this.byTri = new Map();
      this.verifyTexts = [];
      this.broken = null;
      this.inconsistent = new Map(); // event -> why it disagrees with itself
      this.maxGen = 0;
      const touch = (id, i) => { let a = this.byTri.get(id); if (a === undefined) { a = []; this.byTri.set(id, a); } a.push(i); };
      const st = this.copy(this.start);
      for (const t of st.tris.values()) this.maxGen = Math.max(this.maxGen, t.r);
      for (let i = 0; i <= N; i++) {
        if (i % this.kf === 0) this.keyframes.push(this.copy(st));
        if (want.has(i)) for (const c of want.get(i)) this.verifyTexts.push([c, this.canonicalText(st)]);
        if (i === N) break;
        const k = this.k[i];
        if (k === "a") for (const id of this.adds[this.aux[i]]) touch(id, i);
        else if (k === "b") { const a = 2 * this.aux[i]; touch(this.id[i], i); touch(this.kids[a], i); touch(this.kids[a + 1], i); }
        else if (KIND[k] === "move" || k === "r" || k === "s") touch(this.id[i], i);
        try {
          this.apply(st, i);
        } catch (err) {
          this.broken = { event: i, message: err.message };
          break;
        }
        if (k === "b") this.maxGen = Math.max(this.maxGen, st.tris.get(this.kids[2 * this.aux[i]]).r);
        const why = this.selfCheck(st, i);
        if (why !== null) this.inconsistent.set(i, why);
      }
      this.last = this.broken ? this.broken.event : N; // the last frame that can be shown
      this.final = st;
      this.cur = null; this.curI = -1;
    }

    // an event's own claims (a move's p, a split's vertices) against the state its drop or its parent made
    // (st, just after event i); null when they agree or the log makes none
    selfCheck(st, i) {
      const k = this.k[i];
      if (this.pLog && KIND[k] === "move") {
        const q = this.pLog[this.aux[i]];
        const t = st.tris.get(this.id[i]);
        if (q && t && !(sameX(q[0], t.c[0], st.S, this.W) && sameY(q[1], t.c[1], st.S))) {
          return "its p is (" + q.map((x) => x[0] + "/" + x[1]).join(", ") + "), but its drop " + this.dropText[this.aux[i]] +
            " takes P to (" + fracText(t.c[0], st.S) + ", " + fracText(t.c[1], st.S) + ")";
        }
      } else if (this.vLog && k === "b") {
        const q = this.vLog[this.aux[i]];
        const a = 2 * this.aux[i];
        for (let c = 0; q && c < 2; c++) {
          const t = st.tris.get(this.kids[a + c]);
          const w = q.slice(6 * c, 6 * c + 6);
          if (t && !w.every((x, j) => j % 2 === 0 ? sameX(x, t.c[j], st.S, this.W) : sameY(x, t.c[j], st.S))) {
            return "its child " + "AB"[c] + " (" + this.kids[a + c] + ") has the vertices " + w.map((x) => x[0] + "/" + x[1]).join(" ") +
              ", but R4 splits the parent into " + t.c.map((v) => fracText(v, st.S)).join(" ");
          }
        }
      }
      return null;
    }

    stateAt(i) {
      i = Math.max(0, Math.min(i, this.last));
      if (this.cur !== null && this.curI <= i && i - this.curI <= this.kf) {
        // walk forward from where we are
      } else {
        const j = Math.floor(i / this.kf);
        this.cur = this.copy(this.keyframes[j]);
        this.curI = j * this.kf;
      }
      while (this.curI < i) { this.apply(this.cur, this.curI); this.curI += 1; }
      return this.cur;
    }

    // a state that stays valid while this.cur moves on
    snapshotAt(i) { return this.copy(this.stateAt(i)); }

    // the state after event i (what the event makes), without moving the cursor past i
    afterAt(i) {
      const s = this.snapshotAt(i);
      if (i < this.last) this.apply(s, i);
      return s;
    }

    canonicalText(st) {
      const ids = Array.from(st.tris.keys()).sort((a, b) => a - b);
      let out = "";
      for (const id of ids) {
        const t = st.tris.get(id);
        out += id + " " + t.r + " " + t.c.map((v) => fracText(v, st.S)).join(" ") + "\n";
      }
      return out;
    }

    exactOf(st, id) {
      const t = st.tris.get(id);
      if (t === undefined) return null;
      return [t.r].concat(t.c.map((v) => fracText(v, st.S)));
    }

    // ---------------------------------------------------------- describing
    describe(i) {
      const text = this.describeEvent(i);
      return this.inconsistent.has(i) ? "\u26a0 " + text : text;
    }

    describeEvent(i) {
      if (i >= this.N) return "end of the log: the final state";
      const k = this.k[i], id = this.id[i];
      const kind = KIND[k];
      if (kind === "move") {
        const b = this.blk ? this.blk[this.aux[i]] : null;
        return "move " + id + " " + k + " by " + this.dropText[this.aux[i]] + (b === null || b === undefined ? "" : " \u2192 blocker " + (b < 0 ? "floor" : b));
      }
      if (k === "r") return "remove " + id;
      if (k === "s") { const a = 3 * this.aux[i]; return "rest " + id + " cons [" + this.consArr.slice(a, a + 3).map(consName).join(", ") + "]"; }
      if (k === "b") { const a = 2 * this.aux[i]; return "split " + id + " \u2192 " + this.kids[a] + ", " + this.kids[a + 1]; }
      if (k === "a") { const ids = this.adds[this.aux[i]]; return "add row " + ids[0] + "\u2013" + ids[ids.length - 1] + " (" + ids.length + ")"; }
      if (k === "i") return "\u2500\u2500 end of iteration " + id;
      const inf = this.info[i] || {};
      if (k === "p") return "\u2550\u2550 end of pass " + inf.pass + " (level " + inf.level + ", stress " + fmtNum(inf.stress) + ", " + inf.fractures + " fractures of " + inf.n + ")";
      if (k === "l") return "\u2550\u2550 level " + inf.level + " complete (stress " + fmtNum(inf.stress) + ", e = " + (inf.void_ratio || "?") + ", " + inf.triangles + " triangles)";
      return (inf.k || "event") + " " + JSON.stringify(inf);
    }

    subject(i) { // the triangle an event is about, or null
      if (i >= this.N) return null;
      const k = this.k[i];
      return (KIND[k] === "move" || k === "r" || k === "s" || k === "b") ? this.id[i] : null;
    }

    // tape rows that belong to event i: [lo, hi)
    drawsOf(i) {
      const t = this.tape;
      if (!t) return [0, 0];
      let lo = 0, hi = t.n;
      while (lo < hi) { const m = (lo + hi) >> 1; if (t.ev[m] < i) lo = m + 1; else hi = m; }
      let e = lo;
      hi = t.n;
      while (e < hi) { const m = (e + hi) >> 1; if (t.ev[m] <= i) e = m + 1; else hi = m; }
      return [lo, e];
    }

    // the fracture draw of a split event (its pass's draws carry the pass's first event, ascending id)
    splitDraw(i) {
      const t = this.tape;
      if (!t) return -1;
      const [lo, hi] = this.drawsOf(this.passBegin[i]);
      const id = this.id[i];
      for (let j = lo; j < hi; j++) if (t.p[j] === "f" && t.s[j] === id) return j;
      return -1;
    }
  }

  function consName(c) { return c < 0 ? "floor" : String(c); }
  function fmtNum(x) { return x === null || x === undefined ? "?" : Number(x).toPrecision(8).replace(/\.?0+$/, ""); }
  function esc(s) { return String(s).replace(/[&<>"]/g, (ch) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" }[ch])); }

  // -------------------------------------------------------------- the app
  const runs = DATA.runs.map((d, i) => new Run(d, i));
  const G = runs[0];
  const C = runs.length > 1 ? runs[1] : null;
  const DIV = DATA.divergence || null;
  // candidate index of golden event i: the golden events before i of the kinds the candidate logs
  let candIndex = null;
  if (C) {
    const kinds = new Set(C.k.split(""));
    const moveKinds = ["D", "L", "R"];
    if (moveKinds.some((k) => kinds.has(k))) moveKinds.forEach((k) => kinds.add(k)); // a move is a move, whatever its direction
    candIndex = new Int32Array(G.N + 1);
    let n = 0;
    for (let i = 0; i < G.N; i++) { candIndex[i] = n; if (kinds.has(G.k[i])) n += 1; }
    candIndex[G.N] = n;
  }
  const ui = {
    i: 0, sel: null, view: null, images: true, labels: true, ids: null, load: true,
  };

  function frameOf(run, i) {
    if (run === G) return Math.min(i, G.last);
    let j = candIndex[Math.min(i, G.N)];
    if (i >= G.N) j = C.N;
    return Math.min(j, C.last);
  }

  // ----------------------------------------------------------- drawing
  const panels = [];
  function makePanel(run) {
    const div = document.createElement("div");
    div.className = "panel";
    const title = document.createElement("div");
    title.className = "panel-title";
    const svg = document.createElementNS(SVGNS, "svg");
    div.appendChild(title); div.appendChild(svg);
    $("#panels").appendChild(div);
    const p = { run: run, div: div, title: title, svg: svg };
    panels.push(p);
    attachMouse(p);
    return p;
  }

  function size(p) { const r = p.svg.getBoundingClientRect(); return [Math.max(50, r.width), Math.max(50, r.height)]; }

  function fit() {
    const [w, h] = size(panels[0]);
    let top = G.H;
    const st = G.stateAt(ui.i);
    for (const t of st.tris.values()) { const f = floats(t); top = Math.max(top, f[1], f[3], f[5]); }
    const z = Math.min(w / (G.W * 1.5), h / (top * 1.12));
    ui.view = { cx: G.W / 2, cy: top / 2, z: z };
  }

  function minLeg() { return Math.pow(2, -Math.max(G.maxGen, C ? C.maxGen : 0) / 2); }

  function zoomLimits() {
    const [w] = size(panels[0]);
    return [w / (G.W * 40), w / (minLeg() / 16)];
  }

  function focusOn(run, id, i) {
    const st = run.stateAt(frameOf(run, i));
    const t = st.tris.get(id);
    if (!t) return false;
    const f = floats(t);
    const leg = Math.pow(2, -t.r / 2);
    const [w, h] = size(panels[0]);
    const z = Math.min(w, h) / (8 * leg);
    // keep the floor near the bottom edge rather than in the middle of the view
    ui.view = { cx: (f[0] + f[2] + f[4]) / 3, cy: Math.max((f[1] + f[3] + f[5]) / 3, 0.42 * h / z), z: z };
    return true;
  }

  function pointsOf(f, ox, v, w, h) {
    let s = "";
    for (let q = 0; q < 6; q += 2) {
      const x = (f[q] + ox - v.cx) * v.z + w / 2;
      const y = h / 2 - (f[q + 1] - v.cy) * v.z;
      s += x.toFixed(2) + "," + y.toFixed(2) + " ";
    }
    return s;
  }

  // the shifts k W at which a shape with x-range [x0, x1] meets the view
  function shifts(x0, x1, vx0, vx1, W, all) {
    if (!all) return (x1 >= vx0 && x0 <= vx1) ? [0] : [];
    const out = [];
    const k0 = Math.ceil((vx0 - x1) / W), k1 = Math.floor((vx1 - x0) / W);
    for (let k = Math.max(k0, -3); k <= Math.min(k1, 3); k++) out.push(k);
    return out;
  }

  // the load colour scale: viridis, log10 of the load per unit stress over the run's range
  const VIRIDIS = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
  function viridis(u) {
    u = Math.max(0, Math.min(1, u)) * (VIRIDIS.length - 1);
    const k = Math.min(Math.floor(u), VIRIDIS.length - 2), a = u - k;
    const c = VIRIDIS[k].map((v, q) => Math.round(v + a * (VIRIDIS[k + 1][q] - v)));
    return "rgb(" + c.join(",") + ")";
  }
  function loadScale(range) {
    const l0 = Math.log10(range[0]), l1 = Math.log10(range[1]);
    return (v) => viridis(l1 > l0 ? (Math.log10(v) - l0) / (l1 - l0) : 1);
  }
  const NO_LOAD = "#f4f4f4";
  const GEN_COLORS = ["#dfe6ef", "#c9d9ea", "#b3cde3", "#9dc0dc", "#c7e3c0", "#aad6a3", "#f3e1b4", "#ecd08e", "#f2c1a8", "#e9a98a", "#d8b4dc", "#c69bcc"];
  function genColor(r) { return GEN_COLORS[Math.min(Math.max(r, 0), GEN_COLORS.length - 1)]; }

  function hull(pts) { // convex hull (display only), pts [[x, y], ...]
    pts = pts.slice().sort((a, b) => a[0] - b[0] || a[1] - b[1]);
    const cross = (o, a, b) => (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    const lo = [], up = [];
    for (const p of pts) { while (lo.length >= 2 && cross(lo[lo.length - 2], lo[lo.length - 1], p) <= 0) lo.pop(); lo.push(p); }
    for (let q = pts.length - 1; q >= 0; q--) { const p = pts[q]; while (up.length >= 2 && cross(up[up.length - 2], up[up.length - 1], p) <= 0) up.pop(); up.push(p); }
    return lo.slice(0, -1).concat(up.slice(0, -1));
  }

  function render(p) {
    const run = p.run;
    const fi = frameOf(run, ui.i);
    const st = run.stateAt(fi);
    const [w, h] = size(p);
    const v = ui.view;
    const vx0 = v.cx - w / 2 / v.z, vx1 = v.cx + w / 2 / v.z;
    const vy0 = v.cy - h / 2 / v.z, vy1 = v.cy + h / 2 / v.z;
    const W = run.W;
    const parts = [];
    const labels = [];
    const X = (x) => (x - v.cx) * v.z + w / 2, Y = (y) => h / 2 - (y - v.cy) * v.z;
    const tagged = new Set(); // triangles that carry a tag: their plain id label is left out
    const shape = (f, cls, style, label, tag, tid) => {
      if (tid !== undefined) tagged.add(tid);
      const xs = Math.min(f[0], f[2], f[4]), xe = Math.max(f[0], f[2], f[4]);
      const ys = Math.min(f[1], f[3], f[5]), ye = Math.max(f[1], f[3], f[5]);
      if (ye < vy0 || ys > vy1) return;
      for (const k of shifts(xs, xe, vx0, vx1, W, ui.images)) {
        const cl = cls + (k !== 0 ? " image" : "");
        parts.push('<polygon class="' + cl + '"' + (style ? ' style="' + style + '"' : "") + ' points="' + pointsOf(f, k * W, v, w, h) + '"/>');
        if (label !== null && label !== undefined) labels.push([(f[0] + f[2] + f[4]) / 3 + k * W, (f[1] + f[3] + f[5]) / 3, label, tag, tid]);
      }
    };
    // the sample
    parts.push('<defs><pattern id="tv-hatch" width="7" height="7" patternUnits="userSpaceOnUse" patternTransform="rotate(45)">' +
      '<rect width="7" height="7" fill="#1f77b4" fill-opacity="0.12"/><line x1="0" y1="0" x2="0" y2="7" stroke="#1f77b4" stroke-width="2.5" stroke-opacity="0.7"/></pattern></defs>');
    parts.push('<rect x="0" y="0" width="' + w + '" height="' + h + '" fill="#fff"/>');
    const drawLabels = ui.labels;
    let nl = 0;
    // colour by load once a pass has computed loads (before, during initialisation, by generation)
    const loads = ui.load && run.loadIndex() ? run.loadsAt(fi) : null;
    const LI = loads ? run.loadIndex() : null;
    const lcol = LI ? loadScale(LI.range) : null;
    if (LI) {
      parts.push('<defs><pattern id="tv-new" width="6" height="6" patternUnits="userSpaceOnUse" patternTransform="rotate(-45)">' +
        '<rect width="6" height="6" fill="#fff"/><line x1="0" y1="0" x2="0" y2="6" stroke="#999" stroke-width="1.5"/></pattern>' +
        '<linearGradient id="tv-lgrad">' + VIRIDIS.map((c, q) => '<stop offset="' + (q / (VIRIDIS.length - 1)) + '" stop-color="rgb(' + c.join(",") + ')"/>').join("") +
        "</linearGradient></defs>");
    }
    for (const t of st.tris.values()) {
      const f = floats(t);
      const legPx = Math.pow(2, -t.r / 2) * v.z;
      const lab = drawLabels && legPx > 26 && nl < 600 ? t.id : null;
      if (lab !== null) nl++;
      let fill = genColor(t.r);
      if (LI) {
        const ld = loads ? loads.get(t.id) : undefined;
        // a triangle made during the pass has no load until the next pass starts
        fill = ld === undefined || ld === null ? "url(#tv-new)" : ld === 0 ? NO_LOAD : lcol(ld);
      }
      shape(f, "tri", "fill:" + fill, lab, "", undefined);
    }
    // floor and seam
    parts.push('<line class="floor" x1="0" x2="' + w + '" y1="' + Y(0).toFixed(2) + '" y2="' + Y(0).toFixed(2) + '"/>');
    for (let k = Math.ceil(vx0 / W); k <= Math.floor(vx1 / W) && k - Math.ceil(vx0 / W) < 8; k++) {
      parts.push('<line class="seam" x1="' + X(k * W).toFixed(2) + '" x2="' + X(k * W).toFixed(2) + '" y1="0" y2="' + h + '"/>');
    }
    // the event
    const info = [];
    if (fi < run.N) {
      const k = run.k[fi];
      const id = run.id[fi];
      const t = st.tris.get(id);
      if (KIND[k] === "move" && t) {
        const [n, e] = run.drops[run.aux[fi]];
        const s = toFloat(n, e);
        const ux = k === "D" ? 0 : (k === "L" ? -1 : 1);
        const f = floats(t);
        const g = [f[0] + ux * s, f[1] - s, f[2] + ux * s, f[3] - s, f[4] + ux * s, f[5] - s];
        const hp = hull([[f[0], f[1]], [f[2], f[3]], [f[4], f[5]], [g[0], g[1]], [g[2], g[3]], [g[4], g[5]]]);
        const xs = Math.min(...hp.map((q) => q[0])), xe = Math.max(...hp.map((q) => q[0]));
        for (const kk of shifts(xs, xe, vx0, vx1, W, ui.images)) {
          parts.push('<polygon class="swept" points="' + hp.map((q) => X(q[0] + kk * W).toFixed(2) + "," + Y(q[1]).toFixed(2)).join(" ") + '"/>');
        }
        const b = run.blk ? run.blk[run.aux[fi]] : null;
        if (b !== null && b !== undefined && b >= 0 && st.tris.has(b)) shape(floats(st.tris.get(b)), "blocker", "", "blocker " + b, "tag", b);
        if (b === -1) parts.push('<line class="floor hit" x1="0" x2="' + w + '" y1="' + Y(0).toFixed(2) + '" y2="' + Y(0).toFixed(2) + '"/>');
        shape(f, "subject", "", id, "big", id);
        shape(g, "after", "", null);
      } else if (k === "s" && t) {
        const a = 3 * run.aux[fi];
        const cons = run.consArr.slice(a, a + 3);
        "DLR".split("").forEach((d, q) => {
          const c = cons[q];
          if (c >= 0 && st.tris.has(c)) shape(floats(st.tris.get(c)), "cons cons-" + d, "", null);
        });
        if (cons.includes(-1)) parts.push('<line class="floor hit" x1="0" x2="' + w + '" y1="' + Y(0).toFixed(2) + '" y2="' + Y(0).toFixed(2) + '"/>');
        shape(floats(t), "subject", "", id, "big", id);
        const tags = {};
        "DLR".split("").forEach((d, q) => { const c = cons[q]; if (c >= 0) tags[c] = (tags[c] || "") + d; });
        for (const c in tags) { const u = st.tris.get(Number(c)); if (u) { const f = floats(u); shape(f, "cons", "fill:none;stroke:none", tags[c] + " " + c, "tag", Number(c)); } }
      } else if (k === "r" && t) {
        shape(floats(t), "removed", "", "removed " + id, "tag", id);
      } else if (k === "b" && t) {
        const f = floats(t);
        shape(f, "subject", "", id, "big", id);
        const a = 2 * run.aux[fi];
        const mx = (f[2] + f[4]) / 2, my = (f[3] + f[5]) / 2;
        shape([mx, my, f[0], f[1], f[2], f[3]], "child", "", "A " + run.kids[a], "tag");
        shape([mx, my, f[4], f[5], f[0], f[1]], "child", "", "B " + run.kids[a + 1], "tag");
      } else if (k === "a") {
        const ids = run.adds[run.aux[fi]];
        for (let x = 0; x < W; x++) {
          const hh = squareHalves(x, run.H - 1, run.pattern, 1n).map((c) => c.map(Number));
          hh.forEach((c, q) => { const cc = c[0] >= W ? [c[0] - W, c[1], c[2] - W, c[3], c[4] - W, c[5]] : c; shape(cc, "newrow", "", ids[2 * x + q], ""); });
        }
      }
    }
    // the selected triangle; in candidate mode both versions of it after this event
    if (ui.sel !== null) {
      const t = st.tris.get(ui.sel);
      if (t) shape(floats(t), "selected", "", null);
      if (C) {
        const vg = G.afterAt(frameOf(G, ui.i)).tris.get(ui.sel);
        const vc = C.afterAt(frameOf(C, ui.i)).tris.get(ui.sel);
        if (vg) shape(floats(vg), "ver-golden", "", null);
        if (vc) shape(floats(vc), "ver-cand", "", null);
        info.push(["#1f4fb4", "golden after the event"], ["#d62728", "candidate after the event"]);
      }
    }
    // labels on top, placed so that none hides another: the event's triangle's id first, then its tags ("blocker
    // 1080", "DL 17", "A 21"; a tag is wider than its triangle's id: one that would cover a placed label moves just
    // above or below it), then the plain ids that nothing placed covers
    const placed = [];
    const textBox = (sx, sy, text, big) => { const cw = big ? 7.0 : 6.2, half = String(text).length * cw / 2 + 2; return [sx - half, sy - 8, sx + half, sy + 8]; };
    const free = (b) => !placed.some((g) => b[0] < g[2] && g[0] < b[2] && b[1] < g[3] && g[1] < b[3]);
    for (const pass of ["big", "tag", ""]) {
      for (const [x, y, text, tag] of labels) {
        if (tag !== pass) continue;
        if (tag === "" && typeof text === "number" && tagged.has(text)) continue;
        let sx = X(x), sy = Y(y);
        if (sx < -20 || sx > w + 20 || sy < -20 || sy > h + 20) continue;
        let b = textBox(sx, sy, text, tag !== "");
        if (tag === "tag" && !free(b)) {
          const dx = b[2] - b[0];
          const moves = [[0, -17], [0, 17], [0, -34], [0, 34], [-dx, 0], [dx, 0], [-dx, -17], [dx, -17], [-dx, 17], [dx, 17]];
          const spot = moves.map(([mx, my]) => [mx, my, textBox(sx + mx, sy + my, text, true)]).find(([, , c]) => free(c));
          if (spot) { sx += spot[0]; sy += spot[1]; b = spot[2]; }
        } else if (tag === "" && !free(b)) continue;
        placed.push(b);
        parts.push('<text class="' + (tag === "tag" ? "tag" : "lbl" + (tag === "big" ? " big" : "")) + '" x="' + sx.toFixed(1) + '" y="' + sy.toFixed(1) + '">' + esc(text) + "</text>");
      }
    }
    // scale bar and legend
    const bar = Math.pow(2, Math.floor(Math.log2(w / 5 / v.z)));
    parts.push('<line x1="10" x2="' + (10 + bar * v.z).toFixed(1) + '" y1="' + (h - 10) + '" y2="' + (h - 10) + '" stroke="#000" stroke-width="2"/>');
    // its length in d0, the unit of every length of the model
    parts.push('<text class="legend" x="10" y="' + (h - 15) + '">' + esc((bar >= 1 ? String(bar) : "2^" + Math.log2(bar)) + " d\u2080") + "</text>");
    if (LI) {
      // the colour bar: log scale of the load per unit stress, decades marked
      const x0 = 10, y0 = 8, bw = 180;
      const l0 = Math.log10(LI.range[0]), l1 = Math.log10(LI.range[1]);
      parts.push('<rect x="' + x0 + '" y="' + (y0 + 14) + '" width="' + bw + '" height="9" fill="url(#tv-lgrad)" stroke="#555" stroke-width="0.5"/>');
      parts.push('<text class="legend" x="' + x0 + '" y="' + (y0 + 10) + '">load per unit stress L/\u03c3 (d\u2080), log scale</text>');
      // the range's ends, where no decade falls inside it
      if (Math.floor(l1) - Math.ceil(l0) < 1) {
        parts.push('<text class="legend" x="' + x0 + '" y="' + (y0 + 37) + '">' + esc(LI.range[0].toPrecision(2)) + "</text>" +
          '<text class="legend" x="' + (x0 + bw - 24) + '" y="' + (y0 + 37) + '">' + esc(LI.range[1].toPrecision(2)) + "</text>");
      } else for (let d = Math.ceil(l0); d <= Math.floor(l1); d++) {
        const x = x0 + (l1 > l0 ? (d - l0) / (l1 - l0) : 1) * bw;
        parts.push('<line x1="' + x.toFixed(1) + '" x2="' + x.toFixed(1) + '" y1="' + (y0 + 23) + '" y2="' + (y0 + 27) + '" stroke="#333"/>' +
          '<text class="legend" x="' + (x - 8).toFixed(1) + '" y="' + (y0 + 37) + '">10^' + d + "</text>");
      }
      parts.push('<rect x="' + x0 + '" y="' + (y0 + 42) + '" width="12" height="8" fill="' + NO_LOAD + '" stroke="#999" stroke-width="0.5"/>' +
        '<text class="legend" x="' + (x0 + 16) + '" y="' + (y0 + 50) + '">no load</text>' +
        '<rect x="' + (x0 + 70) + '" y="' + (y0 + 42) + '" width="12" height="8" fill="url(#tv-new)" stroke="#999" stroke-width="0.5"/>' +
        '<text class="legend" x="' + (x0 + 86) + '" y="' + (y0 + 50) + '">made during this pass</text>');
    }
    if (!LI) parts.push(genLegend(run, w, h));
    info.forEach(([col, text], q) => {
      parts.push('<rect x="' + (w - 190) + '" y="' + (8 + 16 * q) + '" width="14" height="4" fill="' + col + '"/><text class="legend" x="' + (w - 172) + '" y="' + (13 + 16 * q) + '">' + esc(text) + "</text>");
    });
    p.svg.setAttribute("viewBox", "0 0 " + w + " " + h);
    p.svg.innerHTML = parts.join("");
    const where = run === G ? "" : " (golden event " + ui.i + ")";
    // the title wraps rather than being cut: its parts are spans that break between them
    const bits = [run.label + (run.name && run.name !== run.label ? " " + run.name : "") + ": event " + fi + " / " + run.N + where,
      st.tris.size + " triangles", "scale 2^-" + st.S];
    if (run.broken) bits.push("replay stops at event " + run.broken.event + ": " + run.broken.message);
    if (run.inconsistent.has(fi)) bits.push("\u26a0 this event is not consistent with itself");
    p.title.innerHTML = bits.map((b, q) => '<span class="' + (q < 3 ? "nb" : q === 3 && run.broken ? "err" : "") + '">' + esc(b) + (q < bits.length - 1 ? "," : "") + "</span>").join(" ");
    p.title.title = bits.join(", ");
  }

  // the colours of the generations present in the run, bottom right (wrapping upwards in a narrow panel)
  function genLegend(run, w, h) {
    const n = Math.min(run.maxGen, GEN_COLORS.length - 1);
    const items = [];
    for (let r = 0; r <= n; r++) items.push([genColor(r), r === GEN_COLORS.length - 1 && run.maxGen > r ? r + "+" : String(r)]);
    const cell = (t) => 18 + 6.2 * t.length;
    const right = w - 8, left = Math.max(90, w * 0.35);
    const rows = [[]];
    let x = right;
    for (const it of items.slice().reverse()) {
      if (x - cell(it[1]) < left && rows[rows.length - 1].length) { rows.push([]); x = right; }
      rows[rows.length - 1].push([x - cell(it[1]), it]);
      x -= cell(it[1]);
    }
    const x0 = Math.min(...rows[rows.length - 1].map((c) => c[0]));
    const out = ['<g class="gen-legend"><text class="legend" text-anchor="end" x="' + (x0 - 5).toFixed(1) + '" y="' +
      (h - 12 - 14 * (rows.length - 1)) + '">generation r:</text>'];
    // in the order read: the last row (top) first, each from the left
    for (let q = rows.length - 1; q >= 0; q--) {
      const y = h - 12 - 14 * q;
      for (const [xa, [col, text]] of rows[q].slice().reverse()) {
        out.push('<rect x="' + xa.toFixed(1) + '" y="' + (y - 9) + '" width="12" height="10" fill="' + col + '" stroke="#555" stroke-width="0.6"/>' +
          '<text class="legend" x="' + (xa + 15).toFixed(1) + '" y="' + y + '">' + esc(text) + "</text>");
      }
    }
    out.push("</g>");
    return out.join("");
  }

  // ----------------------------------------------------------- side panel
  function kv(rows) { return '<table class="kv">' + rows.map(([a, b]) => "<tr><td>" + esc(a) + "</td><td>" + b + "</td></tr>").join("") + "</table>"; }

  function drawText(run, j) {
    const t = run.tape;
    const b = t.b[j];
    const u = b / 9007199254740992;
    const p = t.p[j];
    const rows = [["draw", String(t.i0 + j)], ["b", String(b)], ["u", String(u)]];
    if (p === "r") {
      const n = t.s[j];
      const k = n >= 0 ? ((BigInt(b) * BigInt(n)) >> 53n).toString() : "?";
      rows.unshift(["purpose", "remove (R12)"]);
      rows.push(["n", String(n)], ["k = (b n) >> 53", k], ["removed", String(t.o[j])]);
    } else if (p === "d") {
      rows.unshift(["purpose", "diagonal (R8)"]);
      rows.push(["triangle", String(t.s[j])], ["first", u < 0.5 ? "L (u < 0.5)" : "R (u \u2265 0.5)"], ["moved", t.o[j] === 1 ? "L" : t.o[j] === 2 ? "R" : "neither"]);
    } else if (p === "f") {
      const m = t.fx[j];
      rows.unshift(["purpose", "fracture (R16, R17)"]);
      rows.push(["triangle", String(t.s[j])]);
      if (m >= 0) {
        rows.push(["C", String(t.c[m])], ["r", String(t.r[m])]);
        if (t.fk[m] === "p") { rows.push(["Pf", String(t.f[m])], ["u < Pf", String(u < t.f[m])]); const gap = Math.abs(u - t.f[m]); if (gap < 1e-12) rows.push(["near-tie", "|u - Pf| = " + gap.toExponential(3)]); }
        else rows.push(["s (first pass)", String(t.f[m])]);
      }
      rows.push(["fractures", t.o[j] === 1 ? "yes" : "no"]);
    } else rows.unshift(["purpose", esc(p)]);
    return kv(rows);
  }

  function sideInfo() {
    const run = G;
    const i = frameOf(G, ui.i);
    const parts = ["<div class='mono'>#" + i + " " + esc(run.describe(i)) + "</div>"];
    if (C) {
      const j = frameOf(C, ui.i);
      parts.push("<div class='mono'>candidate #" + j + " " + esc(C.describe(j)) + "</div>");
    }
    if (i < run.N) {
      const k = run.k[i];
      const inf = run.info[i];
      if (inf) parts.push(kv(Object.keys(inf).filter((key) => typeof inf[key] !== "object" || inf[key] === null).map((key) => [key, esc(String(inf[key]))])));
      const pb = run.passBegin[i];
      parts.push("<div>" + (run.bounds.length ? "belongs to the phase that starts at event " + pb : "") + "</div>");
      void k;
    }
    for (const r of runs) {
      const j = frameOf(r, ui.i);
      if (r.inconsistent.has(j)) parts.push("<div class='err'>" + esc((runs.length > 1 ? r.label + " " : "") + "event " + j + " is not consistent with itself: " + r.inconsistent.get(j)) + "</div>");
    }
    $("#event-info").innerHTML = parts.join("");
    // draws
    const dparts = [];
    if (run.tape) {
      const [lo, hi] = run.drawsOf(i);
      let shown = 0;
      for (let j = lo; j < hi && shown < 3; j++) {
        if (run.tape.p[j] === "f" && run.k[i] !== "p") continue;
        dparts.push(drawText(run, j)); shown++;
      }
      if (i < run.N && run.k[i] === "b") { const j = run.splitDraw(i); if (j >= 0) dparts.push(drawText(run, j)); }
      if (i < run.N && run.k[i] === "p") {
        const [a, b] = run.drawsOf(run.passBegin[i]);
        const fr = [];
        for (let j = a; j < b; j++) if (run.tape.p[j] === "f" && run.tape.o[j] === 1) fr.push(j);
        dparts.length = 0;
        dparts.push("<div>" + (b - a) + " fracture draws in this pass, " + fr.length + " fractured:</div>");
        for (const j of fr.slice(0, 5)) dparts.push(drawText(run, j));
        if (fr.length > 5) dparts.push("<div>... and " + (fr.length - 5) + " more</div>");
      }
      if (!dparts.length) dparts.push("<div>no draw for this event</div>");
    } else dparts.push("<div>no tape in this run</div>");
    $("#draw-info").innerHTML = dparts.join("");
    // selection
    const s = ui.sel;
    if (s === null) { $("#sel-info").innerHTML = "<div>none (click a triangle or search an id)</div>"; }
    else {
      const rows = [];
      for (const r of runs) {
        const st = r.stateAt(frameOf(r, ui.i));
        const t = st.tris.get(s);
        const pre = runs.length > 1 ? r.label + " " : "";
        if (!t) { rows.push([pre + "triangle " + s, "does not exist at this event"]); continue; }
        const x = t.c.map((v) => fracText(v, st.S));
        rows.push([pre + "triangle", s + " (generation " + t.r + ", leg " + legText(t.r) + ")"]);
        rows.push(["P", esc("(" + x[0] + ", " + x[1] + ")")], ["Q", esc("(" + x[2] + ", " + x[3] + ")")], ["R", esc("(" + x[4] + ", " + x[5] + ")")]);
        const cons = st.cons.get(s);
        rows.push(["constraints", cons ? "[" + cons.map(consName).join(", ") + "] (D, L, R)" : "none recorded"]);
      }
      const evs = G.byTri.get(s) || [];
      rows.push(["events", evs.length + " (first " + (evs.length ? evs[0] : "-") + ", last " + (evs.length ? evs[evs.length - 1] : "-") + ")"]);
      $("#sel-info").innerHTML = kv(rows);
    }
    // list around
    const lo = Math.max(0, i - 6), hi = Math.min(run.N, i + 9);
    const lines = [];
    for (let q = lo; q <= hi; q++) {
      const cls = [q === i ? "cur" : "", run.inconsistent.has(q) ? "bad" : ""].filter((x) => x).join(" ");
      lines.push('<div data-i="' + q + '"' + (cls ? ' class="' + cls + '"' : "") + ">#" + q + " " + esc(run.describe(q)) + "</div>");
    }
    $("#event-list").innerHTML = lines.join("");
  }

  // ----------------------------------------------------------- timeline
  function drawTimeline() {
    const cv = $("#tl-canvas");
    const r = cv.getBoundingClientRect();
    const w = Math.max(100, Math.floor(r.width)), h = Math.max(10, Math.floor(r.height));
    cv.width = w; cv.height = h;
    const ctx = cv.getContext("2d");
    ctx.fillStyle = "#fff"; ctx.fillRect(0, 0, w, h);
    const N = Math.max(1, G.N);
    const PRI = { b: 6, a: 5, r: 4, D: 3, L: 3, R: 3, s: 1 };
    const COL = { b: "#ff7f0e", a: "#2ca02c", r: "#d62728", D: "#1f77b4", L: "#1f77b4", R: "#1f77b4", s: "#bbb" };
    const best = new Array(w).fill(null);
    for (let i = 0; i < G.N; i++) {
      const x = Math.floor(i * w / N);
      const k = G.k[i];
      if (PRI[k] && (best[x] === null || PRI[k] > PRI[best[x]])) best[x] = k;
    }
    for (let x = 0; x < w; x++) if (best[x]) { ctx.fillStyle = COL[best[x]]; ctx.fillRect(x, h * 0.3, 1, h * 0.7); }
    for (const [i, k] of G.bounds) {
      const x = Math.floor(i * w / N) + 0.5;
      ctx.fillStyle = k === "l" ? "#000" : k === "p" ? "#8e44ad" : "#999";
      ctx.fillRect(x, 0, 1, k === "i" ? h * 0.25 : h * 0.3);
    }
    if (DIV) { ctx.fillStyle = "#d62728"; ctx.fillRect(Math.floor(DIV.event * w / N), 0, 3, h); }
    placeCursor();
  }
  function placeCursor() {
    const cv = $("#tl-canvas");
    const w = cv.getBoundingClientRect().width;
    $("#tl-cursor").style.left = (ui.i / Math.max(1, G.N) * w - 1) + "px";
  }

  // ----------------------------------------------------------- test hooks
  function exactDump() {
    const want = ui.ids;
    const out = { event: ui.i, runs: [], layout: layout() };
    for (const r of runs) {
      const fi = frameOf(r, ui.i);
      const st = r.stateAt(fi);
      const ids = want === "all" ? Array.from(st.tris.keys()).sort((a, b) => a - b)
        : (want || [r.subject(fi), ui.sel].filter((x) => x !== null));
      const tris = {}, missing = [];
      for (const id of ids) { const e = r.exactOf(st, id); if (e === null) missing.push(id); else tris[id] = e; }
      const row = { label: r.label, event: fi, scale: st.S, triangles: tris, missing: missing, broken: r.broken,
        inconsistent: r.inconsistent.has(fi) ? r.inconsistent.get(fi) : null };
      const lm = r.loadsAt(fi);
      if (lm) { row.loads = {}; for (const id of ids) if (lm.has(id)) row.loads[id] = lm.get(id); }
      out.runs.push(row);
    }
    return out;
  }

  function publish() {
    const ex = $("#exact");
    ex.textContent = JSON.stringify(multi !== null ? multi : exactDump());
    const s = $("#status");
    s.dataset.ready = "1";
    s.dataset.event = String(ui.i);
    s.dataset.events = String(G.N);
    if (C) s.dataset.candEvent = String(frameOf(C, ui.i));
    s.dataset.sel = ui.sel === null ? "" : String(ui.sel);
    s.dataset.loadMs = String(Math.round(LOAD_MS));
    s.dataset.inconsistent = runs.map((r) => Array.from(r.inconsistent.keys()).map((i) => r.label + ":" + i).join(",")).filter((x) => x).join(",");
    const lay = layout();
    s.dataset.titleCut = String(lay.titleCut);
    s.dataset.labelOverlaps = String(lay.overlaps);
    s.dataset.panelWidth = String(lay.panelWidth);
    s.dataset.legend = lay.legend;
  }

  // what the eye sees (for the tests): titles cut short, an id label under a tag, the narrowest panel, the legend
  function layout() {
    let titleCut = 0, overlaps = 0, panelWidth = Infinity;
    const legend = [], under = [];
    for (const p of panels) {
      const t = p.title;
      if (t.scrollWidth > t.clientWidth + 1 || t.scrollHeight > t.clientHeight + 1) titleCut++;
      panelWidth = Math.min(panelWidth, Math.round(p.div.getBoundingClientRect().width));
      const box = (e) => { try { return e.getBBox(); } catch (err) { return null; } };
      const tags = Array.from(p.svg.querySelectorAll("text.tag")).map((e) => [e.textContent, box(e)]).filter(([, b]) => b && b.width);
      for (const e of p.svg.querySelectorAll("text.lbl")) {
        const b = box(e);
        const g = b && tags.find(([, g]) => b.x < g.x + g.width && g.x < b.x + b.width && b.y < g.y + g.height && g.y < b.y + b.height);
        if (g) { overlaps++; under.push(e.textContent + " under " + g[0]); }
      }
      const lg = p.svg.querySelector("g.gen-legend");
      if (lg) legend.push(Array.from(lg.querySelectorAll("text")).map((e) => e.textContent).join(" "));
    }
    return { titleCut: titleCut, overlaps: overlaps, under: under.join("; "), panelWidth: panelWidth === Infinity ? 0 : panelWidth,
      legend: legend.join(" | ") };
  }

  // ----------------------------------------------------------- state changes
  let LOAD_MS = 0;
  function setEvent(i, opts) {
    ui.i = Math.max(0, Math.min(G.N, Math.floor(i)));
    $("#slider").value = String(ui.i);
    $("#event-input").value = String(ui.i);
    if (opts && opts.focus) { const id = G.subject(frameOf(G, ui.i)); if (id !== null) focusOn(G, id, ui.i); }
    redraw();
  }
  function redraw() {
    for (const p of panels) render(p);
    sideInfo();
    placeCursor();
    publish();
  }
  function select(id) {
    ui.sel = (id === null || id === "" || isNaN(id)) ? null : Number(id);
    redraw();
  }
  function nextOfSel(dir) {
    if (ui.sel === null) return;
    const evs = G.byTri.get(ui.sel) || [];
    if (dir > 0) { const e = evs.find((x) => x > ui.i); if (e !== undefined) setEvent(e); }
    else { let e; for (const x of evs) if (x < ui.i) e = x; if (e !== undefined) setEvent(e); }
  }
  function nextBound(dir) {
    if (dir > 0) { const b = G.bounds.find(([x]) => x > ui.i); setEvent(b ? b[0] : G.N); }
    else { let e = 0; for (const [x] of G.bounds) if (x < ui.i) e = x; setEvent(e); }
  }

  function attachMouse(p) {
    let drag = null;
    p.svg.addEventListener("wheel", (e) => {
      e.preventDefault();
      const r = p.svg.getBoundingClientRect();
      const [w, h] = size(p);
      const v = ui.view;
      const mx = v.cx + (e.clientX - r.left - w / 2) / v.z, my = v.cy - (e.clientY - r.top - h / 2) / v.z;
      const [zmin, zmax] = zoomLimits();
      const z = Math.max(zmin, Math.min(zmax, v.z * Math.pow(1.0015, -e.deltaY)));
      ui.view = { cx: mx - (e.clientX - r.left - w / 2) / z, cy: my + (e.clientY - r.top - h / 2) / z, z: z };
      redraw();
    }, { passive: false });
    p.svg.addEventListener("pointerdown", (e) => { drag = { x: e.clientX, y: e.clientY, v: ui.view, moved: false }; p.svg.setPointerCapture(e.pointerId); p.svg.classList.add("dragging"); });
    p.svg.addEventListener("pointermove", (e) => {
      if (!drag) return;
      const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
      if (Math.abs(dx) + Math.abs(dy) > 3) drag.moved = true;
      if (drag.moved) { ui.view = { cx: drag.v.cx - dx / drag.v.z, cy: drag.v.cy + dy / drag.v.z, z: drag.v.z }; redraw(); }
    });
    p.svg.addEventListener("pointerup", (e) => {
      p.svg.classList.remove("dragging");
      if (drag && !drag.moved) pick(p, e);
      drag = null;
    });
  }

  function pick(p, e) {
    const r = p.svg.getBoundingClientRect();
    const [w, h] = size(p);
    const v = ui.view;
    const x = v.cx + (e.clientX - r.left - w / 2) / v.z, y = v.cy - (e.clientY - r.top - h / 2) / v.z;
    const st = p.run.stateAt(frameOf(p.run, ui.i));
    const W = p.run.W;
    for (const t of st.tris.values()) {
      const f = floats(t);
      for (let k = -2; k <= 2; k++) {
        const xx = x - k * W;
        const s = (ax, ay, bx, by) => (bx - ax) * (y - ay) - (by - ay) * (xx - ax);
        if (s(f[0], f[1], f[2], f[3]) >= 0 && s(f[2], f[3], f[4], f[5]) >= 0 && s(f[4], f[5], f[0], f[1]) >= 0) { select(t.id); $("#search").value = String(t.id); return; }
      }
    }
  }

  // #event=N (open there), ids=1,2|all (what #exact lists), sel=ID, focus=1;
  // for tests: events=a,b,c (#exact lists the frames of several events; with focus=1 each zoomed on its triangle),
  // keys=ArrowRight,Shift+ArrowLeft,n (pressed in order), search=ID (typed in the search box)
  function readHash() {
    const h = new URLSearchParams(location.hash.replace(/^#/, ""));
    let moved = false;
    if (h.has("ids")) ui.ids = h.get("ids") === "all" ? "all" : h.get("ids").split(",").filter((x) => x !== "").map(Number);
    if (h.has("sel")) ui.sel = h.get("sel") === "" ? null : Number(h.get("sel"));
    if (h.has("event")) { setEvent(Number(h.get("event")), { focus: h.has("focus") }); moved = true; }
    if (h.has("search")) { const box = $("#search"); box.value = h.get("search"); box.dispatchEvent(new Event("change")); moved = true; }
    if (h.has("keys")) {
      for (const key of h.get("keys").split(",").filter((x) => x !== "")) {
        const shift = /^Shift[ +]./.test(key); // "+" reads as a space in a URL query
        document.dispatchEvent(new KeyboardEvent("keydown", { key: shift ? key.slice(6) : key, shiftKey: shift, bubbles: true }));
      }
      moved = true;
    }
    if (h.has("events")) {
      const frames = [];
      for (const e of h.get("events").split(",").filter((x) => x !== "")) { setEvent(Number(e), { focus: h.has("focus") }); frames.push(exactDump()); }
      multi = frames;
      moved = true;
    }
    if (moved) publish();
    return moved;
  }
  let multi = null;

  // ----------------------------------------------------------- verification
  async function verify() {
    const el = $("#verify");
    const problems = [];
    let n = 0;
    for (const r of runs) {
      if (r.inconsistent.size) {
        const first = r.inconsistent.keys().next().value;
        problems.push(r.label + " event " + first + " is not consistent with itself" + (r.inconsistent.size > 1 ? " (and " + (r.inconsistent.size - 1) + " more)" : ""));
      }
      if (r.broken) problems.push(r.label + ": the log cannot be replayed at event " + r.broken.event + " (" + r.broken.message + ")");
    }
    const subtle = window.crypto && window.crypto.subtle;
    if (!subtle) {
      el.textContent = problems.length ? problems.join("; ") : "replayed (hashes not checked: no WebCrypto here)";
      el.className = problems.length ? "bad" : "";
      $("#status").dataset.verify = problems.length ? "bad" : "unchecked";
      return;
    }
    for (const r of runs) {
      for (const [c, text] of r.verifyTexts) {
        const buf = await subtle.digest("SHA-256", new TextEncoder().encode(text));
        const hex = Array.from(new Uint8Array(buf)).map((x) => x.toString(16).padStart(2, "0")).join("");
        n += 1;
        if (hex !== c[2]) problems.push(r.label + " " + c[1] + " (event " + c[0] + "): the replayed state's hash differs from the recorded one");
      }
    }
    el.textContent = problems.length ? problems.join("; ") : "exact replay verified: " + n + " recorded state hash" + (n === 1 ? "" : "es") + " match";
    el.className = problems.length ? "bad" : "ok";
    $("#status").dataset.verify = problems.length ? "bad" : "ok";
    $("#status").dataset.verified = String(n);
    $("#status").dataset.problems = problems.join("\n");
  }

  // ----------------------------------------------------------- start
  function init() {
    makePanel(G);
    if (C) makePanel(C);
    $("#slider").max = String(G.N);
    $("#event-input").max = String(G.N);
    $("#event-count").textContent = "of " + G.N + (G.tape ? ", " + G.tape.n + " draws" : "");
    const notes = [].concat(...runs.map((r) => r.notes.map((x) => r.label + ": " + x)), selfNotes());
    if (DIV) {
      const box = $("#divergence");
      box.hidden = false;
      box.textContent = DIV.text + (notes.length ? "\n" + notes.join("\n") : "");
      $("#b-div").hidden = false;
    } else if (notes.length) { const box = $("#divergence"); box.hidden = false; box.textContent = notes.join("\n"); }
    fit();
    $("#slider").addEventListener("input", (e) => setEvent(Number(e.target.value)));
    $("#event-input").addEventListener("change", (e) => setEvent(Number(e.target.value)));
    $("#b-first").onclick = () => setEvent(0);
    $("#b-prev").onclick = () => setEvent(ui.i - 1);
    $("#b-next").onclick = () => setEvent(ui.i + 1);
    $("#b-last").onclick = () => setEvent(G.N);
    $("#b-tprev").onclick = () => nextOfSel(-1);
    $("#b-tnext").onclick = () => nextOfSel(1);
    $("#b-fit").onclick = () => { fit(); redraw(); };
    $("#b-focus").onclick = () => { const id = ui.sel !== null ? ui.sel : G.subject(frameOf(G, ui.i)); if (id !== null && focusOn(G, id, ui.i)) redraw(); };
    $("#b-div").onclick = () => openDivergence();
    $("#c-images").onchange = (e) => { ui.images = e.target.checked; redraw(); };
    $("#c-labels").onchange = (e) => { ui.labels = e.target.checked; redraw(); };
    if (runs.some((r) => r.loadIndex())) {
      $("#c-load-box").hidden = false;
      $("#c-load").onchange = (e) => { ui.load = e.target.checked; redraw(); };
    }
    $("#help-toggle").onclick = () => { $("#help").hidden = !$("#help").hidden; };
    $("#search").addEventListener("change", (e) => {
      const v = e.target.value.trim();
      if (v === "") { select(null); return; }
      const id = Number(v);
      select(id);
      const st = G.stateAt(frameOf(G, ui.i));
      if (!st.tris.has(id)) { const evs = G.byTri.get(id) || []; const nx = evs.find((x) => x >= ui.i); const pv = evs.length ? evs[evs.length - 1] : undefined; const to = nx !== undefined ? nx : pv; if (to !== undefined) setEvent(to); }
      if (focusOn(G, id, ui.i)) redraw();
    });
    $("#event-list").addEventListener("click", (e) => { const d = e.target.closest("[data-i]"); if (d) setEvent(Number(d.dataset.i)); });
    $("#timeline").addEventListener("click", (e) => { const r = $("#tl-canvas").getBoundingClientRect(); setEvent(Math.round((e.clientX - r.left) / r.width * G.N)); });
    document.addEventListener("keydown", (e) => {
      if (e.target.tagName === "INPUT" && e.target.type !== "range" && e.target.type !== "checkbox") return;
      const key = e.key;
      let done = true;
      if (key === "ArrowRight") { if (e.shiftKey) nextOfSel(1); else setEvent(ui.i + 1); }
      else if (key === "ArrowLeft") { if (e.shiftKey) nextOfSel(-1); else setEvent(ui.i - 1); }
      else if (key === "n") nextOfSel(1);
      else if (key === "p") nextOfSel(-1);
      else if (key === "PageDown") setEvent(ui.i + 100);
      else if (key === "PageUp") setEvent(ui.i - 100);
      else if (key === "Home") setEvent(0);
      else if (key === "End") setEvent(G.N);
      else if (key === "]") nextBound(1);
      else if (key === "[") nextBound(-1);
      else if (key === "f") $("#b-focus").onclick();
      else if (key === "0") { fit(); redraw(); }
      else if (key === "d" && DIV) openDivergence();
      else if (key === "/") { $("#search").focus(); }
      else done = false;
      if (done) e.preventDefault();
    });
    window.addEventListener("hashchange", () => { if (!readHash()) redraw(); });
    window.addEventListener("resize", () => { drawTimeline(); redraw(); });
    drawTimeline();
    const open = DATA.open || {};
    if (DIV) { ui.sel = DIV.triangle === null || DIV.triangle === undefined ? null : DIV.triangle; }
    if (open.sel !== undefined && open.sel !== null) ui.sel = open.sel;
    LOAD_MS = performance.now() - T0;
    if (!readHash()) {
      if (DIV) openDivergence();
      else setEvent(open.event || 0);
    }
    LOAD_MS = performance.now() - T0;
    $("#status").dataset.initMs = String(Math.round(LOAD_MS));
    $("#status").dataset.sinceNavMs = String(Math.round(performance.now()));
    publish();
    verify();
  }

  // every run's events that disagree with themselves, the first few of each in words
  function selfNotes() {
    const out = [];
    for (const r of runs) {
      let n = 0;
      for (const [i, why] of r.inconsistent) {
        if (n++ < 3) out.push(r.label + " event " + i + " (" + r.describeEvent(i) + ") is not consistent with itself: " + why);
      }
      if (n > 3) out.push(r.label + ": " + (n - 3) + " more events not consistent with themselves (\u26a0 in the list)");
    }
    return out;
  }

  function openDivergence() {
    ui.sel = DIV.triangle === null || DIV.triangle === undefined ? ui.sel : DIV.triangle;
    ui.i = Math.min(DIV.event, G.N);
    if (ui.sel === null || !focusOn(G, ui.sel, ui.i)) fit();
    setEvent(DIV.event);
  }

  window.triclastView = {
    event: () => ui.i,
    setEvent: (i) => setEvent(i),
    select: (id) => select(id),
    coords: (ids, run) => { const r = runs[run || 0]; const st = r.stateAt(frameOf(r, ui.i)); const o = {}; for (const id of ids) o[id] = r.exactOf(st, id); return o; },
    canonical: (run) => { const r = runs[run || 0]; return r.canonicalText(r.stateAt(frameOf(r, ui.i))); },
    runs: runs,
  };
  init();
})();
