// The live map page of tagfleet-mapper (docs/live-map.md): polls the mapper's /v1/live/*
// endpoints and draws layout, tags, robots and loop closures on one canvas. No DOM node per tag:
// a frame is a few batched paths, so that 10 000 tags and 100 robots stay fluid.
'use strict';
(function () {
  const STATE_PATH = '/v1/live/state';
  const TAGS_PATH = '/v1/live/tags';
  const LAYOUT_PATH = '/v1/live/layout';
  const STATE_POLL_MS = 500;
  const TAGS_POLL_MS = 1000;
  const STATE_COLOURS = { tight: '#1a9850', medium: '#e08a00', loose: '#d73027' };
  const UNKNOWN_STATE_COLOUR = '#6a3d9a';
  const CROSS_ROBOT_COLOUR = '#c51b7d';
  const SAME_ROBOT_COLOUR = '#8c8c8c';
  const HIGHLIGHT_COLOUR = '#1f3fff';
  const TAG_DOT_PX = 5;  // CSS pixels.
  const SEARCH_SCALE = 40;  // Pixels per metre at least, after a search.
  // Unit circles as (cos, sin) pairs, for ellipses of growing size on screen.
  const ring = (n) => Array.from({ length: 2 * n }, (_, i) =>
    (i % 2 ? Math.sin : Math.cos)(2 * Math.PI * Math.floor(i / 2) / n));
  const RING_8 = ring(8), RING_16 = ring(16), RING_48 = ring(48);
  const BATCH = 200;  // Shapes per path (see draw()).

  const canvas = document.getElementById('map');
  const ctx = canvas.getContext('2d', { alpha: false });
  const statusEl = document.getElementById('status');
  const foundEl = document.getElementById('found');
  const legendEl = document.getElementById('legend');

  // The page's model, on window so that tests and the console can read it.
  const model = {
    epoch: null,  // Of the mapper process the tags came from.
    tags: [],  // As /v1/live/tags sends them.
    tagIndex: new Map(),  // EPC -> index into tags.
    tagsVersion: null,
    tagsCount: 0,  // What the last reply's "count" says the map holds.
    mapVersion: 0,
    precisions: [],
    robots: [],
    loopClosures: [],
    loopClosuresTotal: 0,
    graphVersion: 0,
    stateVersion: 0,
    layout: [],
    view: { cx: 0, cy: 0, scale: 10 },  // World centre (m) and CSS pixels per metre.
    userMoved: false,  // After a pan, zoom or search the view is no longer fitted to the data.
    highlight: null,  // EPC.
    frames: 0,
    tagsDrawnMs: null,  // performance.now() of the first frame with every tag.
    lastDrawMs: 0,  // How long the last frame took to draw.
    online: false,
    canvas,
    colours: STATE_COLOURS,  // Of the tag states.
    worldToCanvas,
    canvasToWorld,
    search,
    centreOn,
  };
  window.tagfleetLiveMap = model;

  let dirty = true;
  function requestDraw() {
    if (dirty) return;
    dirty = true;
    requestAnimationFrame(draw);
  }

  // Device pixels of the canvas backing store; y grows downwards, the world's upwards.
  function worldToCanvas(x, y) {
    const k = model.view.scale * devicePixelRatio;
    return [(x - model.view.cx) * k + canvas.width / 2, canvas.height / 2 - (y - model.view.cy) * k];
  }
  function canvasToWorld(px, py) {
    const k = model.view.scale * devicePixelRatio;
    return [(px - canvas.width / 2) / k + model.view.cx, (canvas.height / 2 - py) / k + model.view.cy];
  }
  function centreOn(x, y, scale) {
    model.view.cx = x;
    model.view.cy = y;
    if (scale) model.view.scale = scale;
    requestDraw();
  }

  function resize() {
    const w = Math.max(1, Math.round(canvas.clientWidth * devicePixelRatio));
    const h = Math.max(1, Math.round(canvas.clientHeight * devicePixelRatio));
    if (canvas.width !== w || canvas.height !== h) {
      canvas.width = w;
      canvas.height = h;
    }
    if (!model.userMoved) fit();
    requestDraw();
  }

  // Fits the view to everything known.
  function fit() {
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    const add = (x, y) => {
      x0 = Math.min(x0, x); y0 = Math.min(y0, y); x1 = Math.max(x1, x); y1 = Math.max(y1, y);
    };
    for (const r of model.layout) { add(r.x0_m, r.y0_m); add(r.x1_m, r.y1_m); }
    for (const t of model.tags) add(t.x_m, t.y_m);
    for (const r of model.robots) add(r.x_m, r.y_m);
    if (!(x1 >= x0 && y1 >= y0)) return;
    const w = Math.max(x1 - x0, 1), h = Math.max(y1 - y0, 1);
    const cw = canvas.clientWidth || 800, ch = canvas.clientHeight || 600;
    model.view.cx = (x0 + x1) / 2;
    model.view.cy = (y0 + y1) / 2;
    model.view.scale = 0.9 * Math.min(cw / w, ch / h);
  }

  // Tag states (the inventory's, slam/core/tag_state.h) drawn as an outline only.
  const HOLLOW_STATES = new Set(['missing', 'unplaced']);
  function stateColour(state) { return STATE_COLOURS[state] || UNKNOWN_STATE_COLOUR; }
  function robotColour(i) { return `hsl(${(i * 137.508) % 360}, 75%, 38%)`; }

  function draw() {
    dirty = false;
    const t0 = performance.now();
    const W = canvas.width, H = canvas.height;
    const dpr = devicePixelRatio;
    const k = model.view.scale * dpr;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = '#ffffff';
    ctx.fillRect(0, 0, W, H);
    const visible = (px, py, margin) => px > -margin && py > -margin && px < W + margin && py < H + margin;

    // Layout: storage areas light, walls dark.
    for (const wall of [false, true]) {
      ctx.beginPath();
      for (const r of model.layout) {
        if ((r.kind === 'wall') !== wall) continue;
        const [ax, ay] = worldToCanvas(r.x0_m, r.y1_m);
        ctx.rect(ax, ay, Math.max((r.x1_m - r.x0_m) * k, 1), Math.max((r.y1_m - r.y0_m) * k, 1));
      }
      ctx.fillStyle = wall ? '#4d4d4d' : '#e6e6e6';
      ctx.fill();
    }

    // Loop closures: same-robot ones thin grey, cross-robot ones thicker magenta (solid: dashes
    // cost more than everything else on the canvas together).
    for (const cross of [false, true]) {
      ctx.beginPath();
      for (const c of model.loopClosures) {
        if (c.cross_robot !== cross) continue;
        const [ax, ay] = worldToCanvas(c.xy_m[0], c.xy_m[1]);
        const [bx, by] = worldToCanvas(c.xy_m[2], c.xy_m[3]);
        if (!visible(ax, ay, 0) && !visible(bx, by, 0) && Math.hypot(ax - bx, ay - by) < W + H) continue;
        ctx.moveTo(ax, ay);
        ctx.lineTo(bx, by);
        // A zero-length segment (both inquiries at one place) still shows as a dot.
        if (Math.abs(ax - bx) + Math.abs(ay - by) < 2 * dpr) ctx.rect(ax - 1.5 * dpr, ay - 1.5 * dpr, 3 * dpr, 3 * dpr);
      }
      ctx.lineWidth = (cross ? 2 : 1) * dpr;
      ctx.strokeStyle = cross ? CROSS_ROBOT_COLOUR : SAME_ROBOT_COLOUR;
      ctx.fillStyle = ctx.strokeStyle;
      ctx.fill();
      ctx.stroke();
    }

    // Robots' recent paths.
    ctx.lineWidth = 2 * dpr;
    model.robots.forEach((r, i) => {
      const p = r.path_xy_m;
      if (!p || p.length < 4) return;
      ctx.beginPath();
      for (let j = 0; j < p.length; j += 2) {
        const [x, y] = worldToCanvas(p[j], p[j + 1]);
        if (j === 0) ctx.moveTo(x, y); else ctx.lineTo(x, y);
      }
      const [x, y] = worldToCanvas(r.x_m, r.y_m);
      ctx.lineTo(x, y);
      ctx.strokeStyle = robotColour(i);
      ctx.globalAlpha = 0.55;
      ctx.stroke();
      ctx.globalAlpha = 1;
    });

    // Tags: 95 % ellipses, then dots on top, by state. Ellipses are polygons (the canvas' own
    // ellipse() costs several times as much), and every BATCH shapes go out as one path: a path
    // of thousands of shapes costs more than its parts.
    const byState = new Map();
    for (const t of model.tags) {
      let list = byState.get(t.precision);
      if (!list) byState.set(t.precision, (list = []));
      list.push(t);
    }
    const ox = W / 2 - model.view.cx * k, oy = H / 2 + model.view.cy * k;
    const dot = TAG_DOT_PX * dpr, half = dot / 2;
    ctx.lineWidth = dpr;
    ctx.globalAlpha = 0.45;
    for (const [state, list] of byState) {
      ctx.strokeStyle = stateColour(state);
      ctx.beginPath();
      let n = 0;
      for (const t of list) {
        const e = t.ellipse95;
        const a = e.major_m * k, b = e.minor_m * k;
        if (a < 0.7 * dot) continue;  // Hidden under the tag's own dot.
        const x = t.x_m * k + ox, y = oy - t.y_m * k;
        if (!visible(x, y, a)) continue;
        const ring = a < 8 ? RING_8 : a < 40 ? RING_16 : RING_48;
        const c = Math.cos(e.angle_rad), s = Math.sin(e.angle_rad);
        for (let i = 0; i < ring.length; i += 2) {
          const ex = a * ring[i], ey = b * ring[i + 1];
          const px = x + c * ex - s * ey, py = y - (s * ex + c * ey);
          if (i === 0) ctx.moveTo(px, py); else ctx.lineTo(px, py);
        }
        ctx.closePath();
        if (++n % BATCH === 0) { ctx.stroke(); ctx.beginPath(); }
      }
      ctx.stroke();
    }
    ctx.globalAlpha = 1;
    // Present and moved tags (a moved one is where it was read last) are filled; a missing or
    // unplaced one is only an outline, since nobody should go and pick it there.
    for (const [state, list] of byState) {
      ctx.fillStyle = stateColour(state);
      ctx.strokeStyle = stateColour(state);
      ctx.lineWidth = 1.5 * dpr;
      for (const filled of [true, false]) {
        ctx.beginPath();
        let n = 0;
        const flush = () => { if (filled) ctx.fill(); else ctx.stroke(); };
        for (const t of list) {
          if (HOLLOW_STATES.has(t.state) === filled) continue;
          const x = t.x_m * k + ox, y = oy - t.y_m * k;
          if (!visible(x, y, dot)) continue;
          ctx.rect(Math.round(x - half), Math.round(y - half), dot, dot);
          if (++n % BATCH === 0) { flush(); ctx.beginPath(); }
        }
        flush();
      }
    }
    ctx.lineWidth = dpr;

    // Robots' current poses: a triangle pointing along the heading, and the name.
    const size = 9 * dpr;
    ctx.font = `${11 * dpr}px sans-serif`;
    ctx.textBaseline = 'middle';
    model.robots.forEach((r, i) => {
      const [x, y] = worldToCanvas(r.x_m, r.y_m);
      if (!visible(x, y, 50 * dpr)) return;
      const th = -r.theta_rad;
      ctx.beginPath();
      ctx.moveTo(x + size * Math.cos(th), y + size * Math.sin(th));
      ctx.lineTo(x + size * 0.6 * Math.cos(th + 2.4), y + size * 0.6 * Math.sin(th + 2.4));
      ctx.lineTo(x + size * 0.6 * Math.cos(th - 2.4), y + size * 0.6 * Math.sin(th - 2.4));
      ctx.closePath();
      ctx.fillStyle = robotColour(i);
      ctx.fill();
      ctx.lineWidth = dpr;
      ctx.strokeStyle = '#000';
      ctx.stroke();
      ctx.fillStyle = '#000';
      ctx.fillText(r.robot, x + size + 2 * dpr, y);
    });

    // The searched tag: a ring around it.
    const h = model.highlight !== null ? model.tagIndex.get(model.highlight) : undefined;
    if (h !== undefined) {
      const t = model.tags[h];
      const [x, y] = worldToCanvas(t.x_m, t.y_m);
      ctx.beginPath();
      ctx.arc(x, y, 12 * dpr, 0, 2 * Math.PI);
      ctx.lineWidth = 3 * dpr;
      ctx.strokeStyle = HIGHLIGHT_COLOUR;
      ctx.stroke();
    }

    model.frames++;
    model.lastDrawMs = performance.now() - t0;
    if (model.tagsDrawnMs === null && model.tags.length > 0 && model.tags.length === model.tagsCount) {
      // The frame just drawn is on screen once the next one starts.
      requestAnimationFrame(() => {
        if (model.tagsDrawnMs !== null) return;
        model.tagsDrawnMs = performance.now();
        performance.mark('tags-drawn');
      });
    }
  }

  // --- Data ---

  async function getJson(path) {
    const res = await fetch(path, { cache: 'no-store' });
    if (res.status === 304) return null;
    if (!res.ok) throw new Error(`${path}: HTTP ${res.status}`);
    return res.json();
  }

  function setOnline(online, detail) {
    model.online = online;
    statusEl.classList.toggle('offline', !online);
    if (!online) statusEl.textContent = `no connection to the mapper (${detail}); retrying`;
  }

  function updateStatus() {
    const cross = model.loopClosures.filter((c) => c.cross_robot).length;
    const shown = model.loopClosuresTotal > model.loopClosures.length
      ? ` (newest ${model.loopClosures.length} shown)` : '';
    statusEl.textContent =
      `graph v${model.graphVersion} · ${model.robots.length} robots · ` +
      `${model.tags.length} tags (map v${model.mapVersion}) · ` +
      `${model.loopClosuresTotal} loop closures${shown}, ${cross} cross-robot`;
  }

  async function loadLayout() {
    const layout = await getJson(LAYOUT_PATH);
    if (!layout) return;
    model.layout = layout.rects;
    if (!model.userMoved) fit();
    requestDraw();
  }

  async function pollState() {
    try {
      const s = await getJson(STATE_PATH);
      setOnline(true);
      if (s) {
        if (model.epoch !== null && s.epoch !== model.epoch) {
          // Another mapper process: its tag versions mean nothing here.
          model.tagsVersion = null;
          loadLayout().catch(() => {});
        }
        model.epoch = s.epoch;
        const first = model.robots.length === 0 && s.robots.length > 0;
        model.robots = s.robots;
        model.loopClosures = s.loop_closures;
        model.loopClosuresTotal = s.loop_closures_total;
        model.graphVersion = s.graph_version;
        model.stateVersion = s.state_version;
        if (first && !model.userMoved) fit();
        updateStatus();
        requestDraw();
      }
    } catch (e) {
      setOnline(false, e.message);
    }
    setTimeout(pollState, STATE_POLL_MS);
  }

  function applyTags(reply) {
    if (reply.full) {
      model.tags = reply.tags;
      model.tagIndex = new Map(model.tags.map((t, i) => [t.epc, i]));
    } else {
      for (const t of reply.tags) {
        const i = model.tagIndex.get(t.epc);
        if (i === undefined) {
          model.tagIndex.set(t.epc, model.tags.length);
          model.tags.push(t);
        } else {
          model.tags[i] = t;
        }
      }
    }
    model.tagsVersion = reply.version;
    model.tagsCount = reply.count;
    model.mapVersion = reply.map_version;
    if (model.precisions.length === 0 && reply.precisions) {
      model.precisions = reply.precisions;
      drawLegend();
    }
  }

  async function pollTags() {
    try {
      const query = model.tagsVersion === null ? ''
        : `?since_version=${model.tagsVersion}&epoch=${encodeURIComponent(model.epoch || '')}`;
      const reply = await getJson(TAGS_PATH + query);
      if (reply && performance.getEntriesByName('tags-received').length === 0) {
        performance.mark('tags-received');  // Fetched and parsed; the benchmark splits on it.
      }
      if (reply) {
        const first = model.tags.length === 0 && reply.tags.length > 0;
        model.epoch = model.epoch || reply.epoch;
        applyTags(reply);
        if (first && !model.userMoved) fit();
        updateStatus();
        requestDraw();
      }
    } catch (e) {
      setOnline(false, e.message);
    }
    setTimeout(pollTags, TAGS_POLL_MS);
  }

  function drawLegend() {
    const parts = model.precisions.map((s) => {
      const bound = s.max_major_m !== undefined ? ` ≤ ${s.max_major_m} m` : '';
      return `<span class="swatch" style="background:${stateColour(s.name)}"></span>${s.name}${bound}`;
    });
    legendEl.innerHTML = `tags by 95 % semi-axis: ${parts.join('')}; outlined: missing or unplaced<br>` +
      `loop closures: <span class="line" style="border-color:${SAME_ROBOT_COLOUR};border-top-width:1px"></span>one robot` +
      `<span class="line" style="border-color:${CROSS_ROBOT_COLOUR}"></span>cross-robot`;
  }

  // --- Interaction ---

  // Centres on the tag with this EPC and rings it; false if the map has no such tag.
  function search(text) {
    const epc = String(text).trim().toUpperCase().replace(/[^0-9A-F]/g, '');
    const i = model.tagIndex.get(epc);
    foundEl.classList.toggle('missing', i === undefined);
    if (i === undefined) {
      model.highlight = null;
      foundEl.textContent = epc ? `${epc}: not in the map` : '';
      requestDraw();
      return false;
    }
    const t = model.tags[i];
    model.highlight = epc;
    model.userMoved = true;
    centreOn(t.x_m, t.y_m, Math.max(model.view.scale, SEARCH_SCALE));
    foundEl.textContent =
      `${t.epc}\n(${t.x_m.toFixed(2)}, ${t.y_m.toFixed(2)}) m, 95 % ±${t.ellipse95.major_m.toFixed(2)} m, ` +
      `${t.state}, ${t.precision}, ${t.n_reads} reads, last by ${t.last_robot}`;
    return true;
  }

  document.getElementById('search').addEventListener('submit', (ev) => {
    ev.preventDefault();
    search(document.getElementById('epc').value);
  });

  let drag = null;
  canvas.addEventListener('pointerdown', (ev) => {
    drag = { x: ev.clientX, y: ev.clientY, cx: model.view.cx, cy: model.view.cy };
    canvas.setPointerCapture(ev.pointerId);
    canvas.classList.add('dragging');
  });
  canvas.addEventListener('pointermove', (ev) => {
    if (!drag) return;
    model.userMoved = true;
    model.view.cx = drag.cx - (ev.clientX - drag.x) / model.view.scale;
    model.view.cy = drag.cy + (ev.clientY - drag.y) / model.view.scale;
    requestDraw();
  });
  const endDrag = () => { drag = null; canvas.classList.remove('dragging'); };
  canvas.addEventListener('pointerup', endDrag);
  canvas.addEventListener('pointercancel', endDrag);
  canvas.addEventListener('wheel', (ev) => {
    ev.preventDefault();
    model.userMoved = true;
    // Zoom about the point under the cursor.
    const px = ev.offsetX * devicePixelRatio, py = ev.offsetY * devicePixelRatio;
    const [wx, wy] = canvasToWorld(px, py);
    const f = Math.exp(-ev.deltaY * 0.0015);
    model.view.scale = Math.min(Math.max(model.view.scale * f, 0.05), 2000);
    const [nx, ny] = canvasToWorld(px, py);
    model.view.cx += wx - nx;
    model.view.cy += wy - ny;
    requestDraw();
  }, { passive: false });
  canvas.addEventListener('dblclick', () => { model.userMoved = false; fit(); requestDraw(); });
  window.addEventListener('resize', resize);

  resize();
  requestAnimationFrame(draw);
  loadLayout().catch((e) => setOnline(false, e.message));
  pollState();
  pollTags();
})();
