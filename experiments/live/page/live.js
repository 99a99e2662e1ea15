// The live view's page: reads /events (Server-Sent Events, a running session) or /log
// (a finished run, `hrcscan view`) and shows them. Read-only: it only ever GETs.
// window.hrcscanLive exposes what is displayed (the browser test reads it).
(() => {
  'use strict';
  const token = new URLSearchParams(location.search).get('token');
  const suffix = token ? '?token=' + encodeURIComponent(token) : '';
  const WINDOW_S = 20;  // the live plots scroll over the last 20 s
  const SLACK_S = 2;    // ... and hold up to 2 s more, trimmed in one go (not every frame)
  const DRAW_MS = 100;  // redraw at most every 100 ms (10 Hz; frames arrive at 20 Hz)
  const MIN_DT_S = WINDOW_S / 2000;  // live plots: at most 2000 points over the window (decimated beyond)
  const el = (id) => document.getElementById(id);
  const fmt = (v, d) => (v === null || v === undefined || !isFinite(v)) ? '–' : v.toFixed(d);

  const T = [], FEZ = [], FD = [], UP = [], LO = [];
  const X = [], Y = [], CX = [], CY = [];
  const state = { mode: 'live', frames: 0, draws: 0, records: 0, last: null, counters: null, firstStop: null,
                  error: null };
  window.hrcscanLive = state;

  const width = () => Math.max(320, Math.min(900, window.innerWidth - 380));
  const forcePlot = new uPlot({
    title: 'contact force along the tool axis', width: width(), height: 300,
    // Live: the last WINDOW_S seconds of what is held (the arrays carry up to SLACK_S more).
    scales: { x: { time: false, range: (u, mn, mx) => {
      if (mn === null || mx === null) return [0, 1];
      if (!(mx > mn)) return [mn - 0.5, mn + 0.5];
      return [state.mode === 'live' ? Math.max(mn, mx - WINDOW_S) : mn, mx];
    } } },
    axes: [{ label: 't (s)' }, { label: 'N' }],
    series: [
      { label: 't', value: (u, v) => fmt(v, 2) },
      { label: 'f_ez', stroke: '#1565c0', width: 2, value: (u, v) => fmt(v, 2) },
      { label: 'f_d', stroke: '#2e7d32', width: 1.5, dash: [6, 4], value: (u, v) => fmt(v, 2) },
      { label: 'f_d + 1 N', stroke: '#9e9e9e', width: 1, value: (u, v) => fmt(v, 2) },
      { label: 'f_d − 1 N', stroke: '#9e9e9e', width: 1, value: (u, v) => fmt(v, 2) },
    ],
    bands: [{ series: [3, 4], fill: 'rgba(46,125,50,0.12)' }],
  }, [T, FEZ, FD, UP, LO], el('force-plot'));

  let topPlot = null;
  try {  // uPlot's scatter mode (2): x/y pairs, the TCP seen from above
    topPlot = new uPlot({
      mode: 2, title: 'TCP, top view (RB)', width: 340, height: 300,
      scales: { x: { time: false, auto: true }, y: { auto: true } },
      axes: [{ label: 'x (m)' }, { label: 'y (m)' }],
      legend: { live: false },
      series: [
        {},
        { label: 'measured', stroke: '#1565c0', width: 2, paths: uPlot.paths.linear(), points: { show: false },
          facets: [{ scale: 'x', auto: true }, { scale: 'y', auto: true }] },
        { label: 'commanded', stroke: '#ef6c00', width: 1, dash: [4, 3], paths: uPlot.paths.linear(),
          points: { show: false }, facets: [{ scale: 'x', auto: true }, { scale: 'y', auto: true }] },
      ],
    }, [null, [X, Y], [CX, CY]], el('top-plot'));
  } catch (e) {
    el('top-plot').textContent = 'top view unavailable: ' + e;
  }

  let plottedT = -Infinity;  // the newest record in the plot arrays
  function push(r, decimate) {
    if (r.safety !== 'ok' && !state.firstStop) state.firstStop = r;
    state.records++;
    if (decimate && r.t - plottedT < MIN_DT_S && r.t >= plottedT) return;  // (a restart's smaller t is kept)
    plottedT = r.t;
    T.push(r.t); FEZ.push(r.f_ez); FD.push(r.f_d);
    UP.push(r.f_d === null ? null : r.f_d + 1); LO.push(r.f_d === null ? null : r.f_d - 1);
    X.push(r.x); Y.push(r.y); CX.push(r.cmd_x); CY.push(r.cmd_y);
  }

  function trim() {  // the last WINDOW_S seconds, cut once SLACK_S more have piled up
    if (!T.length || T[0] >= T[T.length - 1] - WINDOW_S - SLACK_S) return;
    const from = T[T.length - 1] - WINDOW_S;
    let n = 0;
    while (n < T.length && T[n] < from) n++;
    if (n) for (const a of [T, FEZ, FD, UP, LO, X, Y, CX, CY]) a.splice(0, n);
  }

  function clear() {
    for (const a of [T, FEZ, FD, UP, LO, X, Y, CX, CY]) a.length = 0;
    plottedT = -Infinity;
  }

  function redraw() {
    forcePlot.setData([T, FEZ, FD, UP, LO]);
    if (topPlot) topPlot.setData([null, [X, Y], [CX, CY]]);
  }

  function showSample(r) {
    state.last = r;
    const force = el('force');
    force.textContent = fmt(r.f_ez, 2);
    force.dataset.t = r.t;
    force.dataset.i = r.i;
    el('fd').textContent = fmt(r.f_d, 1);
    el('angle').textContent = fmt(r.angle_deg, 1);
    el('angle-label').textContent = r.angle_src === 'truth' ? 'tool to normal (truth)' : 'commanded turn';
    el('contact').textContent = r.contact === null ? '–' : (r.contact ? 'contact' : 'free');
    el('clutch').textContent = r.clutch ? 'held' : 'released';
    el('time').textContent = fmt(r.t, 2);
    const box = el('safety-box');
    if (r.safety === 'ok') {
      box.className = 'safety ok';
      el('safety').textContent = 'ok';
      el('safety-detail').textContent = '';
    } else {
      box.className = 'safety stop';
      el('safety').textContent = 'STOP ' + r.safety;
      let figure = '';
      if (r.safety_value !== null) {
        figure = 'reflex figure ' + fmt(r.safety_value, 3) + ' ' + r.safety_unit;
        if (r.safety_unit === 'rad') figure += ' (' + fmt(r.safety_value * 180 / Math.PI, 1) + '°)';
      }
      el('safety-detail').textContent = figure;
    }
    el('safety').dataset.reason = r.safety;
  }

  function showCounters(c) {
    state.counters = c;
    el('ticks').textContent = c.ticks;
    el('late').textContent = c.lateness_p99_s === null ? '–' : fmt(c.lateness_p99_s * 1e3, 3);
    el('ftdrop').textContent = c.ft_records_dropped === null ? 'n/a' : c.ft_records_dropped;
    el('haplost').textContent = c.haptic_packets_lost === null ? 'n/a' : c.haptic_packets_lost;
    el('missed').textContent = c.view_missed;
  }

  // Live: the frames (20 Hz) only append; what they brought is drawn at most every
  // DRAW_MS on an animation frame, and not at all while the page is hidden (then the
  // stream is closed; showing the page again reopens it with the server's recent past).
  let es = null, newest = null, counters = null, dirty = false, drawPending = false, lastDraw = -Infinity;

  function draw() {
    drawPending = false;
    lastDraw = performance.now();
    if (newest) showSample(newest);
    if (counters) showCounters(counters);
    if (dirty) redraw();
    state.draws++;
    newest = counters = null;
    dirty = false;
  }

  function scheduleDraw() {
    if (drawPending || document.hidden) return;
    drawPending = true;
    const wait = Math.max(0, DRAW_MS - (performance.now() - lastDraw));
    setTimeout(() => requestAnimationFrame(draw), wait);
  }

  function connect() {
    es = new EventSource('events' + suffix);
    es.onopen = () => { el('link').textContent = 'live'; };
    es.onerror = () => { el('link').textContent = 'disconnected (retrying)'; };
    es.onmessage = (ev) => {
      const f = JSON.parse(ev.data);
      for (const r of f.records) push(r, true);
      if (f.records.length) { newest = f.records[f.records.length - 1]; dirty = true; }
      counters = f.counters;
      trim();
      state.frames++;
      state.lastFrameMs = Date.now();
      scheduleDraw();
    };
  }

  function live() {
    document.addEventListener('visibilitychange', () => {
      if (document.hidden) {
        if (es) { es.close(); es = null; }
        el('link').textContent = 'paused (page hidden)';
      } else if (!es) {
        clear();  // the new stream starts with the server's recent past
        connect();
      }
    });
    if (!document.hidden) connect();
  }

  function log() {
    el('mode').textContent = 'log';
    fetch('log' + suffix).then((r) => r.json()).then((f) => {
      for (const r of f.records) push(r, false);
      if (f.records.length) showSample(state.firstStop || f.records[f.records.length - 1]);
      showCounters(f.counters);
      redraw();
      el('link').textContent = f.records.length + ' ticks';
      state.frames++;
      state.loaded = true;
    }).catch((e) => { state.error = String(e); el('link').textContent = 'cannot load the log: ' + e; });
  }

  fetch('mode' + suffix).then((r) => r.json()).then((m) => {
    state.mode = m.mode;
    if (m.mode === 'log') log(); else live();
  }).catch((e) => { state.error = String(e); el('link').textContent = 'cannot reach the server: ' + e; });
})();
