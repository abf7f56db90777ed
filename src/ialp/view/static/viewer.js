// ialp viewer: inlined into every page. Builds the page from the JSON in #ialp-data with
// createElement/textContent only: no text from the trace is ever parsed as HTML.
"use strict";
(function () {
  const DATA = JSON.parse(document.getElementById("ialp-data").textContent);

  function el(tag, cls, text) {
    const e = document.createElement(tag);
    if (cls) e.className = cls;
    if (text !== undefined && text !== null) e.textContent = String(text);
    return e;
  }
  function add(parent, ...kids) { for (const k of kids) if (k) parent.appendChild(k); return parent; }
  function fmt(x, d) { return (x === null || x === undefined) ? "-" : Number(x).toFixed(d === undefined ? 2 : d); }
  function sec(x) { return (x === null || x === undefined) ? "-" : (x < 0.1 ? (1000 * x).toFixed(1) + " ms" : Number(x).toFixed(2) + " s"); }
  const SOURCES = ["perception", "llm", "vlm", "instruction", "privileged", "world-sensor", "belief"];
  function srcClass(source) {
    const kind = String(source || "").split(":")[0];
    return SOURCES.includes(kind) ? kind : "other";
  }
  function kv(pairs) {
    const d = el("div", "kv");
    for (const [k, v] of pairs) { add(d, el("span", "k", k), typeof v === "object" && v ? v : el("span", "v", v)); }
    return d;
  }

  // ----------------------------------------------------------------- episode page
  function episodePage() {
    const H = DATA.header || {}, R = DATA.result, steps = DATA.steps || [];
    const head = el("header", "ep");
    add(head, el("h1", null, "Episode: " + (H.task || DATA.source)));
    add(head, el("div", "instruction", H.instruction ? "\u201c" + H.instruction + "\u201d" : ""));
    const meta = el("div", "meta");
    const item = (k, v) => { const s = el("span"); add(s, document.createTextNode(k + " "), el("b", null, v)); meta.appendChild(s); };
    let badge;
    if (R) {
      badge = el("span", "badge " + (R.success ? "ok" : "bad"), R.success ? "SUCCESS" : "FAILURE");
      badge.id = "result";
      meta.appendChild(badge);
      item("ended by", R.ended_by);
      item("goal reached", String(R.goal_reached));
    } else {
      badge = el("span", "badge warn", "NO RESULT (interrupted)"); badge.id = "result"; meta.appendChild(badge);
    }
    item("steps", steps.length);
    item("world", H.world || "-"); item("LLM", H.llm || "-"); item("planner", H.planner || "-"); item("seed", H.seed === undefined ? "-" : H.seed);
    if (R) {
      item("planning", sec(R.planning_s)); item("LLM calls", R.llm_calls);
      const dur = R.durations || {};
      const parts = Object.keys(dur).map(k => k + " " + fmt(dur[k], 1) + " s");
      if (parts.length) item("skills", parts.join(", "));
      item("tokens", (R.prompt_tokens || 0) + " prompt (" + (R.cached_tokens || 0) + " cached), " + (R.completion_tokens || 0) + " generated");
    }
    meta.appendChild(el("span", "keys", "keys: \u2191/\u2193 or j/k step, Home/End, f failed only"));
    head.appendChild(meta);
    document.body.appendChild(head);

    const main = el("main", "ep");
    const nav = el("nav", "timeline");
    const tools = el("div", "tl-tools");
    const lab = el("label");
    const cb = el("input"); cb.type = "checkbox"; cb.id = "failed-only";
    add(lab, cb, document.createTextNode(" failed steps only"));
    const count = el("span", "muted"); count.id = "step-count";
    add(tools, lab, count);
    const ol = el("ol", "steps"); ol.id = "steps";
    add(nav, tools, ol);
    const detail = el("section", "detail"); detail.id = "detail";
    add(main, nav, detail);
    document.body.appendChild(main);

    const overlay = el("div"); overlay.id = "overlay";
    const big = el("img"); big.alt = "frame"; const cap = el("div", "cap");
    add(overlay, big, cap);
    overlay.addEventListener("click", () => overlay.classList.remove("open"));
    document.body.appendChild(overlay);

    const isEnd = s => /^\((stop|alert)\)$/.test(s.action);
    const failed = s => !s.ok;
    const items = [];
    const frag = document.createDocumentFragment();
    steps.forEach((s, i) => {
      const li = el("li", failed(s) ? "failed" : (isEnd(s) ? "end" : "okstep"));
      li.dataset.index = String(i); li.dataset.step = String(s.n);
      add(li, el("span", "n", s.n), el("span", "mono", s.action), el("span", "st", failed(s) ? "\u2717 " + (s.failure || "failed") : (isEnd(s) ? "\u25a0" : "\u2713")));
      li.addEventListener("click", () => select(i));
      items.push(li); frag.appendChild(li);
    });
    ol.appendChild(frag);

    let current = -1;
    function visible() { return items.filter(li => !li.hidden); }
    function updateCount() {
      const v = visible().length, f = steps.filter(failed).length;
      count.textContent = v + " of " + steps.length + " steps (" + f + " failed)";
    }
    cb.addEventListener("change", () => {
      for (let i = 0; i < steps.length; i++) items[i].hidden = cb.checked && !failed(steps[i]);
      updateCount();
      const v = visible();
      if (v.length && (current < 0 || items[current].hidden)) select(Number(v[0].dataset.index));
    });
    function move(delta) {
      const v = visible(); if (!v.length) return;
      let pos = v.findIndex(li => Number(li.dataset.index) === current);
      pos = pos < 0 ? 0 : Math.max(0, Math.min(v.length - 1, pos + delta));
      select(Number(v[pos].dataset.index));
    }
    document.addEventListener("keydown", ev => {
      const typing = ev.target && (ev.target.type === "search" || ev.target.type === "text");
      if (typing && ev.key !== "Escape") return;
      if (ev.key === "Escape") { overlay.classList.remove("open"); return; }
      if (ev.key === "ArrowDown" || ev.key === "j" || ev.key === "ArrowRight") { move(1); ev.preventDefault(); }
      else if (ev.key === "ArrowUp" || ev.key === "k" || ev.key === "ArrowLeft") { move(-1); ev.preventDefault(); }
      else if (ev.key === "Home") { move(-1e9); ev.preventDefault(); }
      else if (ev.key === "End") { move(1e9); ev.preventDefault(); }
      else if (ev.key === "f") { cb.checked = !cb.checked; cb.dispatchEvent(new Event("change")); }
    });

    function select(i) {
      if (i < 0 || i >= steps.length) return;
      if (current >= 0) items[current].classList.remove("sel");
      current = i; items[i].classList.add("sel");
      items[i].scrollIntoView({ block: "nearest" });
      renderStep(steps[i], i);
      if (history.replaceState) history.replaceState(null, "", "#step=" + steps[i].n);
    }

    function candidatesTable(s) {
      const cands = s.candidates || [];
      if (!cands.length) return el("p", "muted", "no candidates recorded");
      const lps = cands.filter(c => c.lp !== null && c.origin !== "null").map(c => c.lp);
      const hs = cands.filter(c => c.origin === "null" && c.h !== null).map(c => c.h);
      const floor = lps.length ? 1.1 * Math.min(...lps, 0) - 0.1 : 0;
      const hmax = hs.length ? Math.max(...hs, 0) + 1 : 1;
      const t = el("table", "cands"); t.id = "candidates";
      cands.forEach(c => {
        const tr = el("tr", c.chosen ? "chosen cand" : "cand");
        tr.dataset.verdict = c.verdict;
        const mark = el("td", null, c.chosen ? "\u2605" : "");
        mark.title = c.chosen ? "chosen" : "";
        const text = el("td", "text mono", c.text);
        if (c.action && c.action !== c.text.trim()) text.title = "parsed: " + c.action;
        const barcell = el("td", "barcell"), track = el("div", "bartrack"), bar = el("div", "bar");
        let value;
        if (c.origin !== "null" && c.lp !== null) {
          const w = floor < 0 ? 100 * (c.lp - floor) / (0 - floor) : 100;
          bar.style.width = Math.max(0, Math.min(100, w)).toFixed(2) + "%";
          bar.dataset.logprob = String(c.lp);
          track.title = "summed token log-probability " + fmt(c.lp, 3) + " (p = " + Number(Math.exp(c.lp)).toPrecision(3) + ", " + c.n + " tokens)";
          value = el("td", "num", fmt(c.lp, 2));
        } else if (c.h !== null) {
          bar.className = "bar h";
          bar.style.width = (100 * (hmax - c.h) / hmax).toFixed(2) + "%";
          bar.dataset.h = String(c.h);
          track.title = "no LLM: h_add after the action = " + c.h + " (shorter bar: farther from the goal)";
          value = el("td", "num", "h=" + c.h);
        } else {
          bar.style.width = "0%";
          track.title = c.origin === "null" ? "chosen without an LLM: no probability" : "no log-probability recorded";
          value = el("td", "num", "-");
        }
        add(track, bar); add(barcell, track);
        const okv = c.verdict === "ok";
        const verdict = el("td", "verdict " + (okv ? "ok" : "no"), c.verdict || "-");
        const comp = Object.keys(c.components || {}).filter(k => !(k === "h" && c.origin === "null")).map(k => k + "=" + (c.components[k] === null ? "-" : Number(c.components[k]).toPrecision(3))).join(" ");
        const reason = el("td", "reason", c.reason + (comp ? (c.reason ? " \u00b7 " : "") + comp : ""));
        add(tr, mark, text, barcell, value, verdict, reason);
        t.appendChild(tr);
      });
      return t;
    }

    function factsTable(s) {
      const wrap = el("div");
      const legend = el("div", "legend");
      const seen = {};
      for (const f of s.facts) seen[srcClass(f[2])] = (seen[srcClass(f[2])] || 0) + 1;
      for (const k of [...SOURCES, "other"]) if (seen[k]) legend.appendChild(el("span", "src src-" + k, k + " " + seen[k]));
      wrap.appendChild(legend);
      const t = el("table", "facts"); t.id = "facts";
      for (const f of s.facts) {
        const cls = srcClass(f[2]);
        const tr = el("tr", (f[1] ? "true" : "false") + " fact-" + cls);
        tr.dataset.source = cls;
        const conf = el("td", "num"), bar = el("span", "conf"), fill = el("i");
        fill.style.width = (100 * (f[3] === null ? 1 : f[3])).toFixed(0) + "%";
        add(bar, fill); add(conf, bar, document.createTextNode(fmt(f[3], 2)));
        const evText = typeof f[4] === "string" ? f[4] : (f[4] && Object.keys(f[4]).length ? JSON.stringify(f[4]) : "");
        const ev = el("td", "reason mono", evText);
        add(tr, el("td", "atom mono", f[0]), el("td", null, f[1] ? "true" : "false"), add(el("td"), el("span", "src src-" + cls, f[2])), conf, ev);
        t.appendChild(tr);
      }
      wrap.appendChild(t);
      return wrap;
    }

    function problemBlock(s) {
      const src = {};
      for (const f of s.facts) if (f[1]) src[f[0].replace(/\s+/g, " ")] = f[2];
      const pre = el("pre", "problem");
      for (const line of (s.problem || "").split("\n")) {
        const sp = el("span", null, line || " ");
        const atom = line.trim().replace(/\s+/g, " ");
        if (src[atom]) { sp.className = "fact-" + srcClass(src[atom]); sp.title = src[atom]; }
        pre.appendChild(sp);
      }
      return pre;
    }

    function framesBlock(s) {
      const box = el("div", "frames"); box.id = "frames";
      for (const f of s.frames) {
        for (const kind of ["rgb", "depth", "seg"]) {
          if (!f[kind]) continue;
          const fig = el("figure"), img = el("img", "thumb");
          img.src = f[kind]; img.alt = f.what + " " + kind; img.loading = "lazy";
          img.addEventListener("click", () => { big.src = f[kind]; cap.textContent = "step " + s.n + ": " + f.what + " (" + kind + ")"; overlay.classList.add("open"); });
          add(fig, img, el("figcaption", null, f.what + " \u00b7 " + kind));
          box.appendChild(fig);
        }
      }
      return box;
    }

    function renderStep(s, i) {
      detail.textContent = "";
      const h2 = el("h2"); h2.id = "step-title";
      add(h2, document.createTextNode("Step " + s.n + " \u00b7 "), el("span", "mono", s.action), document.createTextNode(" "),
        el("span", "badge " + (s.ok ? "ok" : "bad"), s.ok ? "ok" : (s.failure || "failed")));
      detail.appendChild(h2);
      if (s.frames && s.frames.length) { add(detail, el("h3", null, "Camera frames (" + s.frames.length + ")"), framesBlock(s)); }
      add(detail, el("h3", null, "Candidates (" + (s.candidates || []).length + ")"), candidatesTable(s));
      const dur = Object.keys(s.durations || {}).map(k => k + " " + fmt(s.durations[k], 1) + " s").join(", ");
      add(detail, el("h3", null, "Chosen action and outcome"), kv([
        ["action", el("span", "mono", s.action)],
        ["why", s.reason || "-"],
        ["rounds", s.rounds === undefined || s.rounds === null ? "-" : s.rounds],
        ["outcome", s.ok ? "ok" : (s.failure || "failed") + (s.about.length ? " (" + s.about.join(", ") + ")" : "")],
        ["skill says", s.outcome || "-"],
        ["skill durations", (dur || "-") + (s.modelled ? " (modelled)" : "")],
      ]));
      const delta = el("div", "delta mono");
      if (!s.added.length && !s.removed.length) delta.appendChild(el("span", "muted", i === 0 ? "(first step: the whole :init below is new)" : "no change in the believed state"));
      for (const a of s.added) delta.appendChild(el("div", "add", "+ " + a));
      for (const a of s.removed) delta.appendChild(el("div", "rem", "\u2212 " + a));
      add(detail, el("h3", null, "Believed state since the previous step"), delta);
      add(detail, el("h3", null, "Goal"), el("div", "mono", s.goal || "-"));
      const A = s.augment || {};
      const aug = [];
      if (A.objects) aug.push(["objects", A.objects.join(", ")]);
      if (A.relations) aug.push(["relations", A.relations]);
      if (A.goal_method) aug.push(["goal method", A.goal_method]);
      if (A.extraction) aug.push(["extraction", el("span", "mono", A.extraction)]);
      if (A.extraction_error) aug.push(["extraction error", A.extraction_error]);
      if (A.overridden && A.overridden.length) aug.push(["overridden", A.overridden.join(", ")]);
      if (aug.length) add(detail, el("h3", null, "Augmentation"), kv(aug));
      if (A.goal_candidates && A.goal_candidates.length) {
        const t = el("table", "cands");
        for (const g of A.goal_candidates) add(t, add(el("tr"), el("td", "text mono", g.text), el("td", "reason", g.english), el("td", "num", "lp " + fmt(g.lp, 2)), el("td", "num", (g.rank_by || "rank") + " " + fmt(g.rank, 2))));
        add(detail, el("h3", null, "Goal candidates"), t);
      }
      add(detail, el("h3", null, "Facts (" + s.facts.length + ") by source and confidence"), factsTable(s));
      const det = el("details"); det.open = true;
      add(det, el("summary", null, "PDDL problem (its :init is the believed state; lines coloured by the fact's source)"), problemBlock(s));
      add(detail, el("h3", null, "Augmented problem"), det);
      const tm = s.timings || {}, tk = s.tokens || {};
      add(detail, el("h3", null, "Timings and tokens"), kv([
        ["planning", sec(tm.planning_s)], ["LLM", sec(tm.llm_s)], ["augmentation", sec(tm.augment_s)], ["skill (wall)", sec(tm.skill_wall_s)],
        ["LLM calls", s.llm_calls], ["tokens", (tk.prompt || 0) + " prompt, " + (tk.cached || 0) + " cached, " + (tk.evaluated || 0) + " evaluated, " + (tk.completion || 0) + " generated"],
      ]));
      if (s.pose) add(detail, el("h3", null, "Believed base pose"), el("div", "mono", s.pose.map(v => fmt(v, 3)).join(", ")));
      if (s.privileged && s.privileged !== "{}") {
        const p = el("details");
        add(p, el("summary", null, "privileged: what the world knows and the planner never saw (for judging)"), el("pre", "problem", s.privileged));
        add(detail, el("h3", null, "Privileged (judge only)"), p);
      }
    }

    updateCount();
    const m = /step=(\d+)/.exec(location.hash);
    const start = m ? steps.findIndex(s => String(s.n) === m[1]) : 0;
    if (steps.length) select(start < 0 ? 0 : start);
    else detail.appendChild(el("p", "muted", "the trace has no steps"));
  }

  // ----------------------------------------------------------------- run page
  function runPage() {
    const rows = DATA.episodes || [];
    const head = el("header", "ep");
    add(head, el("h1", null, "Benchmark run: " + DATA.title));
    const ok = rows.filter(r => r.success).length;
    const meta = el("div", "meta");
    add(meta, el("span", "badge " + (ok ? "ok" : "bad"), ok + " / " + rows.length + " succeeded"));
    for (const s of DATA.sources || []) meta.appendChild(el("span", "mono", s));
    head.appendChild(meta);
    document.body.appendChild(head);
    const tools = el("div", "run-tools");
    const sel = el("select"); sel.id = "outcome-filter";
    for (const [v, t] of [["all", "all episodes"], ["fail", "failed only"], ["success", "succeeded only"]]) { const o = el("option", null, t); o.value = v; sel.appendChild(o); }
    const q = el("input"); q.type = "search"; q.placeholder = "filter: task, planner, model..."; q.id = "text-filter";
    const count = el("span", "muted"); count.id = "episode-count";
    add(tools, sel, q, count);
    document.body.appendChild(tools);
    const wrap = el("div", "run-wrap");
    const t = el("table", "runs"); t.id = "episodes";
    const cols = [["#", "i"], ["task", "task"], ["seed", "seed"], ["result", "success"], ["ended by", "ended_by"], ["steps", "steps"], ["failed skills", "failed_skills"],
      ["LLM calls", "llm_calls"], ["planning s", "planning_s"], ["planner", "planner"], ["model", "model"], ["mode", "mode"], ["trace", "link"]];
    const thead = el("thead"), hr = el("tr");
    let sortKey = "i", asc = true;
    cols.forEach(([label, key]) => { const th = el("th", null, label); th.addEventListener("click", () => { asc = sortKey === key ? !asc : true; sortKey = key; draw(); }); hr.appendChild(th); });
    add(thead, hr); t.appendChild(thead);
    const tbody = el("tbody"); t.appendChild(tbody);
    add(wrap, t); document.body.appendChild(wrap);
    rows.forEach((r, i) => { r.i = i + 1; r._text = [r.task, r.planner, r.model, r.mode, r.ended_by].join(" ").toLowerCase(); });
    function draw() {
      const f = sel.value, needle = q.value.trim().toLowerCase();
      const shown = rows.filter(r => (f === "all" || (f === "fail") === !r.success) && (!needle || r._text.includes(needle)));
      shown.sort((a, b) => { const x = a[sortKey], y = b[sortKey]; const c = (x > y) - (x < y); return asc ? c : -c; });
      tbody.textContent = "";
      const frag = document.createDocumentFragment();
      for (const r of shown) {
        const tr = el("tr", r.success ? "success" : "fail");
        const link = el("td");
        if (r.link) { const a = el("a", null, r.link_text || "open"); a.href = r.link; link.appendChild(a); } else link.appendChild(el("span", "muted", "no trace"));
        add(tr, el("td", "num", r.i), el("td", "mono", r.task), el("td", "num", r.seed === null || r.seed === undefined ? "-" : r.seed), el("td", "res", r.success ? "success" : "failure"),
          el("td", null, r.ended_by), el("td", "num", r.steps), el("td", "num", r.failed_skills), el("td", "num", r.llm_calls), el("td", "num", fmt(r.planning_s, 2)),
          el("td", null, r.planner), el("td", "mono", r.model), el("td", null, r.mode), link);
        frag.appendChild(tr);
      }
      tbody.appendChild(frag);
      count.textContent = shown.length + " of " + rows.length + " episodes";
    }
    sel.addEventListener("change", draw); q.addEventListener("input", draw);
    draw();
  }

  if (DATA.kind === "run") runPage(); else episodePage();
  document.body.dataset.ready = "1";
})();
