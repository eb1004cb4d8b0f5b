/*
 * gripper-eval offline HTML report: the front end (plain JavaScript, no build step).
 *
 * The page, as the C++ side assembles it: a div#ge-app, then a
 *   script type="application/json" id="ge-data" holding the data, in which every "<"
 *   followed by "/" is written "<\/" (JSON reads it back the same),
 * then three.min.js (r111, global THREE), OrbitControls.js (THREE.OrbitControls) and this
 * file, each inside its own script element. This file holds no "<" "/" pair, so it may be
 * embedded as it is (report.css neither).
 *
 * What it sets on <body> (visible in `chromium --headless --dump-dom`):
 *   data-ge-errors   "0", then the number of errors caught (window.onerror,
 *                    unhandledrejection, a failed build or bad data); each is also shown
 *                    at the top of the page (#ge-errors).
 *   data-ge-ready    "1" once the page (and the view a URL hash asks for) is built
 *                    without an error; absent otherwise.
 *   data-ge-ready-ms milliseconds from navigation start to ready (performance.now()).
 *   data-ge-webgl    "1" if a WebGL context could be made, "0" if not (the viewer then
 *                    shows a message; that is not an error). Set when the viewer first
 *                    opens (a hash, a click, or the first viewer slot scrolled into sight),
 *                    since making a context can take 0.1-2 s with a software renderer.
 *   data-ge-view     "T/V" of the view in the 3-D viewer, once one is open.
 *   data-ge-replay   "T/V/K" of the replay loaded, data-ge-frame its frame index.
 *
 * URL hash (read on load and on hashchange):
 *   #view=T/V        opens the 3-D viewer on view V of task T (0-based) and scrolls to it.
 *   #replay=T/V/K    the same, and loads replay K of that view at its middle frame
 *                    (floor((frames - 1) / 2)), paused.
 *
 * Element ids: #ge-app, #ge-data, #ge-errors, #ge-task-T (a task's section),
 * #ge-viewer-slot-T (where task T's viewer goes), #ge-viewer (the one viewer, moved
 * between tasks; one WebGL renderer for the whole page, made when a viewer first opens).
 *
 * Frames: the world W is z up; poses are [tx, ty, tz, qw, qx, qy, qz], lengths in m.
 * The gripper frame G has its origin at the TCP, +z the approach, +y the closing axis.
 */
(function () {
  'use strict';

  var body = document.body;
  var errorCount = 0;
  var errorBox = null;
  var pendingErrors = [];
  body.dataset.geErrors = '0';

  // Counts an error into data-ge-errors and shows it at the top of the page.
  function reportError(message) {
    errorCount += 1;
    body.dataset.geErrors = String(errorCount);
    if (body.dataset.geReady === '1') delete body.dataset.geReady;
    var text = String(message);
    if (!errorBox) {
      pendingErrors.push(text);
      return;
    }
    errorBox.hidden = false;
    errorBox.appendChild(el('li', null, text));
  }

  window.onerror = function (message, source, line, column, error) {
    var where = line ? ' (line ' + line + (column ? ':' + column : '') + ')' : '';
    reportError('Error: ' + (error && error.message ? error.message : message) + where);
    return false;
  };
  window.onunhandledrejection = function (event) {
    var r = event.reason;
    reportError('Unhandled rejection: ' + (r && r.message ? r.message : String(r)));
  };

  // ---------------------------------------------------------------- DOM helpers
  var SVG_NS = 'http://www.w3.org/2000/svg';

  // An element with attributes (class, text via 'text', events via 'on*' functions) and children.
  function el(tag, attrs, children) {
    var e = document.createElement(tag);
    setAttrs(e, attrs);
    append(e, children);
    return e;
  }
  function svgEl(tag, attrs, children) {
    var e = document.createElementNS(SVG_NS, tag);
    setAttrs(e, attrs);
    append(e, children);
    return e;
  }
  function setAttrs(e, attrs) {
    if (!attrs) return;
    Object.keys(attrs).forEach(function (k) {
      var v = attrs[k];
      if (v === undefined || v === null || v === false) return;
      if (k.slice(0, 2) === 'on' && typeof v === 'function') e.addEventListener(k.slice(2), v);
      else if (k === 'text') e.textContent = v;
      else e.setAttribute(k, v === true ? '' : String(v));
    });
  }
  function append(e, children) {
    if (children === undefined || children === null) return;
    if (!Array.isArray(children)) children = [children];
    children.forEach(function (c) {
      if (c === undefined || c === null || c === false) return;
      e.appendChild(typeof c === 'object' ? c : document.createTextNode(String(c)));
    });
  }
  function clear(e) {
    while (e.firstChild) e.removeChild(e.firstChild);
  }

  // ---------------------------------------------------------------- numbers
  function isNum(x) {
    return typeof x === 'number' && isFinite(x);
  }
  // Decimals that show x to about three significant figures (at least three decimals below 10).
  function decimalsFor(x) {
    var a = Math.abs(x);
    if (a >= 1000) return 0;
    if (a >= 100) return 1;
    if (a >= 10) return 2;
    if (a >= 0.01 || a === 0) return 3;
    return Math.min(8, Math.ceil(-Math.log10(a)) + 2);
  }
  function fmt(x, decimals) {
    if (!isNum(x)) return '\u2013';
    return x.toFixed(decimals === undefined ? decimalsFor(x) : decimals);
  }
  function fmtMeanSd(m, seeds) {
    if (!m || !isNum(m.mean)) return '\u2013';
    var d = decimalsFor(m.mean);
    var s = fmt(m.mean, d);
    if (seeds > 1 && isNum(m.sd)) s += ' \u00b1 ' + fmt(m.sd, d);
    return s;
  }
  function fmtMm(x) {
    return isNum(x) ? fmt(x * 1000, Math.abs(x) < 0.01 ? 2 : 1) + ' mm' : '\u2013';
  }

  // ---------------------------------------------------------------- colours
  var GRIPPER_PALETTE = ['#4e79a7', '#f28e2b', '#e15759', '#76b7b2', '#59a14f', '#edc948',
    '#b07aa1', '#ff9da7', '#9c755f', '#bab0ac'];
  var VERDICT_DEFAULTS = {
    success: '#2ca02c', interference: '#ff7f0e', unstable: '#9467bd', missed: '#1f77b4',
    dropped: '#d62728', slipped: '#e377c2', low_wrench: '#bcbd22', fixed_collision: '#8c564b',
    blocked: '#7f7f7f', unreachable: '#17becf'
  };
  var gripperColours = {};
  function gripperColour(name) {
    if (!(name in gripperColours)) {
      var n = Object.keys(gripperColours).length;
      gripperColours[name] = n < GRIPPER_PALETTE.length ? GRIPPER_PALETTE[n] :
        'hsl(' + Math.round((n * 137.5) % 360) + ',55%,50%)';
    }
    return gripperColours[name];
  }

  // ---------------------------------------------------------------- state
  var data = null;
  var verdicts = [];  // [{name, colour}]
  var METRICS = [
    {key: 'S', label: 'S', chart: true, title: 'success share'},
    {key: 'C', label: 'C', chart: true, title: 'coverage'},
    {key: 'W', label: 'W', chart: true, title: 'mean epsilon of the successes'},
    {key: 'W20', label: 'W20', chart: true, title: 'mean epsilon of the best fifth'},
    {key: 'robustness', label: 'R', title: 'robustness'},
    {key: 'alignment', label: 'A', title: 'alignment'},
    {key: 'stress_index', label: 'stress', title: 'stress index'},
    {key: 'volume_index', label: 'volume', title: 'volume index'},
    {key: 'Q', label: 'Q', title: 'combined quality'}
  ];

  // ---------------------------------------------------------------- page
  function main() {
    var t0 = performance.now();
    var app = document.getElementById('ge-app');
    if (!app) {
      app = el('div', {id: 'ge-app'});
      body.insertBefore(app, body.firstChild);
    }
    errorBox = el('ul', {id: 'ge-errors', class: 'ge-errors', hidden: true});
    app.appendChild(errorBox);
    pendingErrors.splice(0).forEach(function (m) {
      errorBox.hidden = false;
      errorBox.appendChild(el('li', null, m));
    });

    var source = document.getElementById('ge-data');
    if (!source) throw new Error('no #ge-data element in the page');
    data = JSON.parse(source.textContent);
    verdicts = (data.verdicts || []).map(function (v, i) {
      return {name: v.name || 'verdict ' + i,
        colour: v.colour || VERDICT_DEFAULTS[v.name] || GRIPPER_PALETTE[i % GRIPPER_PALETTE.length]};
    });
    var tasks = data.tasks || [];
    tasks.forEach(function (t) {
      (t.grippers || []).forEach(function (g) { gripperColour(g.name); });
    });
    if (data.title) document.title = data.title;

    app.appendChild(buildHeader(tasks));
    if ((data.failed_tasks || []).length) app.appendChild(buildFailed(data.failed_tasks));
    linked.title = el('h2', null);
    linked.section = el('section', {class: 'ge-linked', id: 'ge-viewer-slot-linked', hidden: true}, [linked.title]);
    app.appendChild(linked.section);
    tasks.forEach(function (t, ti) { app.appendChild(buildTask(t, ti)); });
    app.appendChild(el('footer', {class: 'ge-footer'},
      [data.generated_by || 'gripper-eval', ' \u00b7 ', tasks.length + ' task' + (tasks.length === 1 ? '' : 's')]));

    window.addEventListener('hashchange', function () { applyHash(true); });
    window.addEventListener('resize', function () { if (viewer) viewer.resize(); });
    applyHash(false);
    if (!viewer) watchSlots();
    body.dataset.geScriptMs = String(Math.round(performance.now() - t0));
  }

  function buildHeader(tasks) {
    var nViews = 0, nGrasps = 0;
    tasks.forEach(function (t) {
      (t.views || []).forEach(function (v) {
        nViews += 1;
        nGrasps += (v.grasps && v.grasps.id) ? v.grasps.id.length : 0;
      });
    });
    var kind = data.kind === 'evaluate' ? 'evaluation' : data.kind === 'study' ? 'study' : (data.kind || '');
    var nav = null;
    if (tasks.length > 1) {
      nav = el('nav', {class: 'ge-nav'}, tasks.map(function (t, ti) {
        return el('a', {href: '#', onclick: function (e) {
          e.preventDefault();
          document.getElementById('ge-task-' + ti).scrollIntoView();
        }}, t.name || 'task ' + ti);
      }));
    }
    return el('header', {class: 'ge-header'}, [
      el('h1', null, data.title || 'gripper-eval report'),
      el('p', {class: 'ge-meta'}, [kind ? kind + ' \u00b7 ' : '', tasks.length + ' task' + (tasks.length === 1 ? '' : 's'),
        ' \u00b7 ' + nViews + ' 3-D view' + (nViews === 1 ? '' : 's') + ' with ' + nGrasps.toLocaleString('en-US') + ' grasps',
        data.generated_by ? ' \u00b7 ' + data.generated_by : '']),
      nav
    ]);
  }

  function buildFailed(failed) {
    return el('section', {class: 'ge-failed'}, [
      el('h2', null, 'Failed tasks (' + failed.length + ')'),
      el('ul', null, failed.map(function (f) {
        return el('li', null, [el('strong', null, f.task || '?'), ': ', f.reason || '']);
      }))
    ]);
  }

  function buildTask(task, ti) {
    var grippers = task.grippers || [];
    var sec = el('section', {class: 'ge-task', id: 'ge-task-' + ti}, [
      el('h2', null, [el('span', {class: 'ge-task-index'}, 'Task ' + (ti + 1)), ' ', task.name || '']),
      task.description ? el('p', {class: 'ge-desc'}, task.description) : null
    ]);
    if (grippers.length) {
      sec.appendChild(el('div', {class: 'ge-summary', id: 'ge-summary-' + ti}, [
        legendOfGrippers(grippers), chartOfTask(grippers), tableOfMetrics(grippers), tableOfCounts(grippers)]));
    } else {
      sec.appendChild(el('p', {class: 'ge-note'}, 'No gripper was evaluated on this task.'));
    }
    if ((task.separability || []).length) sec.appendChild(tableOfSeparability(task.separability));
    if ((task.views || []).length) sec.appendChild(buildSlot(task, ti));
    return sec;
  }

  function legendOfGrippers(grippers) {
    return el('div', {class: 'ge-glegend'}, grippers.map(function (g) {
      return el('span', null, [el('i', {class: 'ge-swatch', style: 'background:' + gripperColour(g.name)}), g.name]);
    }));
  }

  // Fig. 5: per metric a group of bars, one per gripper, scaled to the best gripper's mean.
  function chartOfTask(grippers) {
    var n = grippers.length;
    var metrics = METRICS.filter(function (m) { return m.chart; });
    var barW = n <= 3 ? 40 : n <= 5 ? 30 : n <= 8 ? 22 : 12;
    var groupW = n * barW + (n - 1) * 2;
    var gap = 36, left = 44, top = 16, plotH = 170, bottom = 44;
    var maxRel = 1;
    var groups = metrics.map(function (m) {
      var best = null, bestName = null;
      grippers.forEach(function (g) {
        var v = g.metrics && g.metrics[m.key];
        if (v && isNum(v.mean) && (best === null || v.mean > best)) { best = v.mean; bestName = g.name; }
      });
      var ok = best !== null && best > 0;
      grippers.forEach(function (g) {
        var v = g.metrics && g.metrics[m.key];
        if (ok && v && isNum(v.mean)) {
          var hi = v.mean + (g.seeds > 1 && isNum(v.sd) ? v.sd : 0);
          maxRel = Math.max(maxRel, hi / best);
        }
      });
      return {m: m, best: ok ? best : null, bestName: bestName};
    });
    var yMax = Math.ceil(Math.min(maxRel, 3) * 5 - 1e-9) / 5;
    var width = left + metrics.length * groupW + (metrics.length - 1) * gap + 16;
    var height = top + plotH + bottom;
    var y = function (rel) { return top + plotH * (1 - Math.max(0, Math.min(rel, yMax)) / yMax); };
    var svg = svgEl('svg', {class: 'ge-chart', width: width, height: height, viewBox: '0 0 ' + width + ' ' + height,
      role: 'img', 'aria-label': 'S, C, W and W20 per gripper relative to the best gripper'});
    for (var k = 0; k <= Math.round(yMax * 5); k++) {
      var rel = k / 5, yy = y(rel);
      svg.appendChild(svgEl('line', {x1: left - 4, x2: width - 8, y1: yy, y2: yy, class: rel === 1 ? 'ge-grid ge-grid-one' : 'ge-grid'}));
      svg.appendChild(svgEl('text', {x: left - 7, y: yy + 3.5, class: 'ge-tick', 'text-anchor': 'end', text: rel.toFixed(1)}));
    }
    svg.appendChild(svgEl('text', {x: 11, y: top + plotH / 2, class: 'ge-axis', 'text-anchor': 'middle',
      transform: 'rotate(-90 11 ' + (top + plotH / 2) + ')', text: 'relative to the best'}));
    groups.forEach(function (gr, mi) {
      var x0 = left + mi * (groupW + gap);
      var cx = x0 + groupW / 2;
      svg.appendChild(svgEl('text', {x: cx, y: top + plotH + 17, class: 'ge-group', 'text-anchor': 'middle', text: gr.m.label},
        svgEl('title', {text: gr.m.title})));
      svg.appendChild(svgEl('text', {x: cx, y: top + plotH + 31, class: 'ge-best', 'text-anchor': 'middle',
        text: gr.best === null ? 'undefined' : 'best ' + fmt(gr.best)}));
      grippers.forEach(function (g, gi) {
        var v = g.metrics && g.metrics[gr.m.key];
        var x = x0 + gi * (barW + 2);
        if (gr.best === null || !v || !isNum(v.mean)) {
          svg.appendChild(svgEl('text', {x: x + barW / 2, y: top + plotH - 4, class: 'ge-null', 'text-anchor': 'middle', text: '\u2013'},
            svgEl('title', {text: g.name + ': ' + gr.m.label + ' undefined'})));
          return;
        }
        var r = v.mean / gr.best;
        var tip = g.name + ': ' + gr.m.label + ' ' + fmtMeanSd(v, g.seeds) + ' (' + r.toFixed(3) + ' of the best)';
        svg.appendChild(svgEl('rect', {x: x, y: y(r), width: barW, height: Math.max(0, top + plotH - y(r)),
          fill: gripperColour(g.name), class: 'ge-bar'}, svgEl('title', {text: tip})));
        var labelY = y(r);
        if (g.seeds > 1 && isNum(v.sd)) {
          var lo = y((v.mean - v.sd) / gr.best), hi = y((v.mean + v.sd) / gr.best);
          var mx = x + barW / 2, cap = Math.min(6, barW / 3);
          svg.appendChild(svgEl('path', {class: 'ge-whisker',
            d: 'M' + mx + ' ' + lo + 'V' + hi + 'M' + (mx - cap) + ' ' + hi + 'H' + (mx + cap) +
               'M' + (mx - cap) + ' ' + lo + 'H' + (mx + cap)}));
          labelY = Math.min(labelY, hi);
        }
        if (barW >= 20) {
          svg.appendChild(svgEl('text', {x: x + barW / 2, y: labelY - 3, class: 'ge-val', 'text-anchor': 'middle', text: r.toFixed(2)}));
        }
      });
    });
    svg.appendChild(svgEl('line', {x1: left - 4, x2: width - 8, y1: top + plotH, y2: top + plotH, class: 'ge-base'}));
    return el('div', {class: 'ge-chart-wrap'}, svg);
  }

  function tableOfMetrics(grippers) {
    var present = METRICS.filter(function (m) {
      return m.chart || grippers.some(function (g) { return g.metrics && g.metrics[m.key] !== undefined; });
    });
    var best = {};
    present.forEach(function (m) {
      grippers.forEach(function (g) {
        var v = g.metrics && g.metrics[m.key];
        if (v && isNum(v.mean) && (best[m.key] === undefined || v.mean > best[m.key])) best[m.key] = v.mean;
      });
    });
    var head = el('tr', null, [el('th', null, 'gripper'), el('th', {class: 'num'}, 'seeds')].concat(
      present.map(function (m) { return el('th', {class: 'num', title: m.title}, m.label); })));
    var rows = grippers.map(function (g) {
      return el('tr', null, [
        el('td', null, [el('i', {class: 'ge-swatch', style: 'background:' + gripperColour(g.name)}), g.name]),
        el('td', {class: 'num'}, isNum(g.seeds) ? String(g.seeds) : '\u2013')
      ].concat(present.map(function (m) {
        var v = g.metrics && g.metrics[m.key];
        var isBest = grippers.length > 1 && v && isNum(v.mean) && v.mean === best[m.key];
        return el('td', {class: 'num' + (isBest ? ' ge-bestcell' : '')}, fmtMeanSd(v, g.seeds));
      })));
    });
    return el('table', {class: 'ge-table ge-metrics'}, [
      el('caption', null, 'Metrics, mean \u00b1 sd over the seeds (best in bold; \u2013 undefined)'),
      el('thead', null, head), el('tbody', null, rows)]);
  }

  function tableOfCounts(grippers) {
    var keys = [];
    verdicts.forEach(function (v) {
      if (grippers.some(function (g) { return g.counts && g.counts[v.name] !== undefined; })) keys.push(v.name);
    });
    grippers.forEach(function (g) {
      Object.keys(g.counts || {}).forEach(function (k) {
        if (k !== 'episodes' && keys.indexOf(k) < 0) keys.push(k);
      });
    });
    if (!keys.length && !grippers.some(function (g) { return g.counts; })) return null;
    var head = el('tr', null, [el('th', null, 'gripper'), el('th', {class: 'num'}, 'episodes')].concat(
      keys.map(function (k) { return el('th', {class: 'num'}, k.replace(/_/g, ' ')); })));
    var rows = grippers.map(function (g) {
      var c = g.counts || {};
      return el('tr', null, [el('td', null, g.name), el('td', {class: 'num'}, isNum(c.episodes) ? c.episodes.toLocaleString('en-US') : '\u2013')]
        .concat(keys.map(function (k) {
          var x = c[k];
          var share = isNum(x) && isNum(c.episodes) && c.episodes > 0 ? ' (' + (100 * x / c.episodes).toFixed(1) + ' %)' : '';
          return el('td', {class: 'num'}, isNum(x) ? [x.toLocaleString('en-US'), el('span', {class: 'ge-share'}, share)] : '\u2013');
        })));
    });
    return el('details', {class: 'ge-counts'}, [el('summary', null, 'Episode counts per verdict'),
      el('table', {class: 'ge-table'}, [el('thead', null, head), el('tbody', null, rows)])]);
  }

  function tableOfSeparability(pairs) {
    var cols = ['S', 'C', 'W', 'W20', 'SCW'];
    return el('div', {class: 'ge-sep'}, el('table', {class: 'ge-table'}, [
      el('caption', null, 'Separability: |mean a \u2212 mean b| over the pooled sd, per metric; SCW in (S, C, W) scaled to the best (\u2013 undefined)'),
      el('thead', null, el('tr', null, [el('th', null, 'a'), el('th', null, 'b')].concat(cols.map(function (c) {
        return el('th', {class: 'num'}, c);
      })))),
      el('tbody', null, pairs.map(function (p) {
        return el('tr', null, [el('td', null, p.a), el('td', null, p.b)].concat(cols.map(function (c) {
          return el('td', {class: 'num'}, fmt(p[c], 2));
        })));
      }))]));
  }

  // ---------------------------------------------------------------- viewer slots
  var slots = [];  // per task: {slot, select, placeholder, task}
  // A view a URL hash names is shown here, under the header, so that it is in sight without
  // scrolling (a headless --screenshot draws the page from its top, whatever the scroll).
  var linked = {section: null, title: null};

  function buildSlot(task, ti) {
    var select = el('select', {class: 'ge-view-select', 'aria-label': 'view',
      onchange: function () { openView(ti, Number(select.value), false); }},
      task.views.map(function (v, vi) {
        var n = v.grasps && v.grasps.id ? v.grasps.id.length : 0;
        var r = (v.replays || []).length;
        return el('option', {value: vi}, v.gripper + ' \u00b7 seed ' + v.seed + ' \u2014 ' + n.toLocaleString('en-US') +
          ' grasps' + (r ? ', ' + r + ' replay' + (r === 1 ? '' : 's') : ''));
      }));
    var placeholder = el('button', {class: 'ge-placeholder', type: 'button',
      onclick: function () { openView(ti, Number(select.value), false); }},
      [el('strong', null, 'Open the 3-D viewer'), el('span', null, 'the scene, every grasp coloured by its verdict, and the replays')]);
    var slot = el('div', {class: 'ge-slot', id: 'ge-viewer-slot-' + ti}, [placeholder]);
    slots[ti] = {slot: slot, select: select, placeholder: placeholder, task: task};
    return el('div', {class: 'ge-viewer-section'}, [
      el('div', {class: 'ge-view-bar'}, [el('h3', null, '3-D view'), el('label', null, ['view ', select])]),
      slot]);
  }

  // Opens the viewer on the first slot scrolled into sight, once, if no hash opened one.
  function watchSlots() {
    if (!('IntersectionObserver' in window)) return;
    var io = new IntersectionObserver(function (entries) {
      for (var i = 0; i < entries.length; i++) {
        if (entries[i].isIntersecting && !viewer) {
          var ti = slots.findIndex(function (s) { return s && s.slot === entries[i].target; });
          io.disconnect();
          if (ti >= 0) openView(ti, Number(slots[ti].select.value), false);
          return;
        }
      }
    }, {rootMargin: '0px 0px -20% 0px'});
    slots.forEach(function (s) { if (s) io.observe(s.slot); });
  }

  function parseHash() {
    var h = decodeURIComponent(location.hash.replace(/^#/, ''));
    var m = /^view=(\d+)\/(\d+)$/.exec(h);
    if (m) return {t: +m[1], v: +m[2], k: null};
    m = /^replay=(\d+)\/(\d+)\/(\d+)$/.exec(h);
    if (m) return {t: +m[1], v: +m[2], k: +m[3]};
    return null;
  }

  function applyHash(fromEvent) {
    var h = parseHash();
    if (!h) return;
    var task = (data.tasks || [])[h.t];
    var bad = null;
    if (!task) bad = 'no task ' + h.t;
    else if (!(task.views || [])[h.v]) bad = 'task ' + h.t + ' has no view ' + h.v;
    else if (h.k !== null && !(task.views[h.v].replays || [])[h.k]) bad = 'view ' + h.t + '/' + h.v + ' has no replay ' + h.k;
    if (bad) {
      showNotice('The link ' + location.hash + ' names nothing here: ' + bad + '.');
      return;
    }
    openView(h.t, h.v, fromEvent, true);
    if (h.k !== null && viewer && viewer.ok) {
      viewer.loadReplay(h.k);
      var n = task.views[h.v].replays[h.k].frames.length;
      viewer.setFrame(Math.floor((n - 1) / 2));
    }
    if (fromEvent && viewer) viewer.render();
  }

  function showNotice(text) {
    var app = document.getElementById('ge-app');
    var n = el('p', {class: 'ge-notice'}, text);
    app.insertBefore(n, errorBox.nextSibling);
  }

  // ---------------------------------------------------------------- WebGL
  var gl = null;  // {canvas, context} from the probe, handed to the renderer
  function probeWebGL() {
    var ok = false;
    try {
      if (typeof THREE !== 'undefined' && THREE.WebGLRenderer && window.WebGLRenderingContext) {
        var canvas = document.createElement('canvas');
        var attrs = {antialias: true, alpha: false, depth: true, stencil: true, premultipliedAlpha: true,
          preserveDrawingBuffer: false, powerPreference: 'default', failIfMajorPerformanceCaveat: false};
        var ctx = canvas.getContext('webgl', attrs) || canvas.getContext('experimental-webgl', attrs);
        if (ctx) {
          gl = {canvas: canvas, context: ctx};
          ok = true;
        }
      }
    } catch (e) {
      ok = false;
    }
    body.dataset.geWebgl = ok ? '1' : '0';
  }

  var viewer = null;

  // Opens view vi of task ti in the viewer: in the task's slot, or at the top if linked.
  function openView(ti, vi, scroll, isLinked) {
    var s = slots[ti];
    if (!s) return;
    if (!viewer) viewer = createViewer();
    s.select.value = String(vi);
    if (isLinked) {
      clear(linked.title);
      append(linked.title, [el('span', {class: 'ge-task-index'}, 'Task ' + (ti + 1)), ' ', data.tasks[ti].name || '',
        el('span', {class: 'ge-linked-note'}, ' — the view the link names; its summary is below')]);
      linked.section.hidden = false;
    } else {
      linked.section.hidden = true;
    }
    viewer.attach(ti, isLinked ? linked.section : s.slot);
    viewer.show(ti, vi);
    if (scroll) (isLinked ? linked.section : s.slot).scrollIntoView({block: 'start'});
  }

  // The one viewer of the page: its DOM moves into the slot of the task it shows.
  function createViewer() {
    var root = el('div', {id: 'ge-viewer', class: 'ge-viewer'});
    var current = {ti: -1};
    var v = {ok: false, root: root};

    v.attach = function (ti, container) {
      if (current.ti >= 0 && slots[current.ti]) slots[current.ti].placeholder.hidden = false;
      slots[ti].placeholder.hidden = container === slots[ti].slot;
      if (root.parentNode !== container) container.appendChild(root);
      current.ti = ti;
    };

    probeWebGL();
    if (body.dataset.geWebgl !== '1' || !gl) {
      root.appendChild(el('div', {class: 'ge-nowebgl'}, [el('strong', null, 'The 3-D viewer needs WebGL, which this browser does not offer.'),
        el('span', null, ' The summaries and tables are complete without it; open the report in a browser with WebGL (or hardware acceleration) enabled to see the scenes, the grasps and the replays.')]));
      v.show = function (ti, vi) { body.dataset.geView = ti + '/' + vi; };
      v.resize = v.render = v.loadReplay = v.setFrame = function () {};
      return v;
    }
    var renderer;
    try {
      renderer = new THREE.WebGLRenderer({canvas: gl.canvas, context: gl.context, antialias: true});
    } catch (e) {
      body.dataset.geWebgl = '0';
      root.appendChild(el('div', {class: 'ge-nowebgl'}, [el('strong', null, 'The 3-D viewer could not start WebGL: '), e.message]));
      v.show = function () {};
      v.resize = v.render = v.loadReplay = v.setFrame = function () {};
      return v;
    }
    v.ok = true;
    return buildViewer(v, root, renderer, current);
  }

  // ---------------------------------------------------------------- geometry helpers
  function setPose(obj, p) {
    obj.position.set(p[0], p[1], p[2]);
    obj.quaternion.set(p[4], p[5], p[6], p[3]).normalize();
  }
  function checkPose(p, where) {
    if (!Array.isArray(p) || p.length !== 7 || !p.every(isNum)) throw new Error(where + ': a pose must be 7 numbers [tx,ty,tz,qw,qx,qy,qz]');
  }
  // A flat-shaded BufferGeometry of a triangle mesh; throws naming the mesh when it is malformed.
  function meshGeometry(m, where) {
    var v = m.vertices || [], t = m.triangles || [];
    if (v.length % 3 || t.length % 3) throw new Error(where + ': vertices and triangles must come in threes');
    var nv = v.length / 3;
    for (var i = 0; i < t.length; i++) {
      if (!(t[i] >= 0 && t[i] < nv)) throw new Error(where + ': triangle index ' + t[i] + ' is out of range (' + nv + ' vertices)');
    }
    var pos = new Float32Array(t.length * 3);
    for (i = 0; i < t.length; i++) {
      pos[3 * i] = v[3 * t[i]];
      pos[3 * i + 1] = v[3 * t[i] + 1];
      pos[3 * i + 2] = v[3 * t[i] + 2];
    }
    var g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
    g.computeVertexNormals();
    g.computeBoundingBox();
    g.computeBoundingSphere();
    return g;
  }
  function lambert(colour, opacity) {
    var o = {color: colour, side: THREE.DoubleSide};
    if (opacity !== undefined && opacity < 1) {
      o.transparent = true;
      o.opacity = opacity;
      o.depthWrite = false;
    }
    return new THREE.MeshLambertMaterial(o);
  }

  var COLOUR = {part: 0x5b7fa6, neighbour: 0xa9bfd6, fixed: 0x9a9a9a, voxel: 0x9c6b3f, plane: 0xc4ccd4,
    ghost: 0x3c3c3c, gripper: 0x707a84, highlight: 0xffd400};

  // The static scene of a task: {group, bodies: {name: Object3D}, rest: {name: pose}, box}.
  function buildTaskScene(task, ti) {
    var sc = task.scene || {};
    var group = new THREE.Group();
    var bodies = {}, rest = {};
    var box = new THREE.Box3();
    // Adds one object; a malformed one is reported (and counted) and left out, not fatal.
    function guarded(fn) {
      return function () {
        try {
          return fn.apply(null, arguments);
        } catch (e) {
          reportError(e.message);
          return null;
        }
      };
    }
    var addMesh = guarded(function (m, colour, where, bodyName, opacity) {
      checkPose(m.X_W, where + '.X_W');
      var mesh = new THREE.Mesh(meshGeometry(m, where), lambert(colour, opacity));
      setPose(mesh, m.X_W);
      mesh.name = m.name || where;
      group.add(mesh);
      mesh.updateMatrixWorld(true);
      box.union(new THREE.Box3().copy(mesh.geometry.boundingBox).applyMatrix4(mesh.matrixWorld));
      if (bodyName) {
        bodies[bodyName] = mesh;
        rest[bodyName] = m.X_W.slice();
      }
      return mesh;
    });
    var where = 'tasks[' + ti + '].scene';
    if (sc.part) addMesh(sc.part, COLOUR.part, where + '.part', 'part');
    (sc.neighbours || []).forEach(function (n, k) { addMesh(n, COLOUR.neighbour, where + '.neighbours[' + k + ']', 'neighbour:' + k); });
    (sc.meshes || []).forEach(function (m, k) { addMesh(m, COLOUR.fixed, where + '.meshes[' + k + ']', null, 0.85); });
    (sc.boxes || []).forEach(guarded(function (b, k) {
      var w = where + '.boxes[' + k + ']';
      checkPose(b.X_W, w + '.X_W');
      if (!Array.isArray(b.size) || b.size.length !== 3) throw new Error(w + '.size must be 3 numbers');
      var mesh = new THREE.Mesh(new THREE.BoxBufferGeometry(b.size[0], b.size[1], b.size[2]), lambert(COLOUR.fixed, 0.85));
      setPose(mesh, b.X_W);
      mesh.name = b.name || w;
      group.add(mesh);
      mesh.updateMatrixWorld(true);
      mesh.geometry.computeBoundingBox();
      box.union(new THREE.Box3().copy(mesh.geometry.boundingBox).applyMatrix4(mesh.matrixWorld));
    }));
    var cells = sc.voxels && sc.voxels.cells;
    if (cells && cells.length) {
      if (cells.length % 4) throw new Error(where + '.voxels.cells must come in fours (x, y, z, size)');
      var n = cells.length / 4;
      var inst = new THREE.InstancedMesh(new THREE.BoxBufferGeometry(1, 1, 1), lambert(COLOUR.voxel), n);
      var m = new THREE.Matrix4();
      for (var i = 0; i < n; i++) {
        var s = cells[4 * i + 3];
        m.makeScale(s, s, s).setPosition(cells[4 * i], cells[4 * i + 1], cells[4 * i + 2]);
        inst.setMatrixAt(i, m);
        box.expandByPoint(new THREE.Vector3(cells[4 * i], cells[4 * i + 1], cells[4 * i + 2]));
      }
      inst.frustumCulled = false;
      inst.name = 'voxels';
      group.add(inst);
    }
    if (box.isEmpty()) box.set(new THREE.Vector3(-0.1, -0.1, -0.1), new THREE.Vector3(0.1, 0.1, 0.1));
    var size = box.getSize(new THREE.Vector3());
    var extent = Math.max(size.x, size.y, size.z, 0.05);
    var centre = box.getCenter(new THREE.Vector3());
    (sc.planes || []).forEach(guarded(function (p, k) {
      var w = where + '.planes[' + k + ']';
      if (!Array.isArray(p.point) || !Array.isArray(p.normal)) throw new Error(w + ': a plane needs point and normal');
      var nrm = new THREE.Vector3(p.normal[0], p.normal[1], p.normal[2]);
      if (!(nrm.length() > 0)) throw new Error(w + '.normal must not be zero');
      nrm.normalize();
      var pt = new THREE.Vector3(p.point[0], p.point[1], p.point[2]);
      var c = centre.clone().sub(nrm.clone().multiplyScalar(centre.clone().sub(pt).dot(nrm)));
      var sq = new THREE.Group();
      var side = 4 * extent;
      var plane = new THREE.Mesh(new THREE.PlaneBufferGeometry(side, side), lambert(COLOUR.plane, 0.45));
      plane.renderOrder = -1;
      sq.add(plane);
      var grid = new THREE.GridHelper(side, gridDivisions(side), 0x8d98a3, 0xb4bcc4);
      grid.rotation.x = Math.PI / 2;
      grid.position.z = 1e-4 * extent;
      sq.add(grid);
      sq.position.copy(c);
      sq.quaternion.setFromUnitVectors(new THREE.Vector3(0, 0, 1), nrm);
      sq.name = p.name || w;
      group.add(sq);
    }));
    return {group: group, bodies: bodies, rest: rest, box: box, extent: extent};
  }
  // Grid lines 1, 2 or 5 times a power of ten apart, about 20 over the side.
  function gridDivisions(side) {
    var step = Math.pow(10, Math.floor(Math.log10(side / 20)));
    if (side / step > 40) step *= 5; else if (side / step > 20) step *= 2;
    return Math.max(2, Math.round(side / step));
  }

  // The gripper's parts (in G), as a group to place at X_WG, and its parts one by one.
  function buildGripper(parts, name, colour, opacity) {
    var group = new THREE.Group();
    var meshes = (parts || []).map(function (p, k) {
      var where = 'gripper_parts.' + name + '[' + k + ']';
      checkPose(p.X_G, where + '.X_G');
      var mesh = new THREE.Mesh(meshGeometry(p, where), lambert(colour, opacity));
      setPose(mesh, p.X_G);
      mesh.name = p.name || where;
      group.add(mesh);
      return mesh;
    });
    return {group: group, meshes: meshes};
  }

  // ---------------------------------------------------------------- the viewer
  function buildViewer(v, root, renderer, current) {
    var canvas = renderer.domElement;
    canvas.className = 'ge-canvas';
    canvas.id = 'ge-canvas';
    renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    renderer.setClearColor(0xf4f6f8, 1);
    var scene = new THREE.Scene();
    var camera = new THREE.PerspectiveCamera(40, 1.5, 0.001, 100);
    camera.up.set(0, 0, 1);
    scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8070, 0.75));
    var sun = new THREE.DirectionalLight(0xffffff, 0.6);
    sun.position.set(0.4, -0.6, 1);
    scene.add(sun);
    var controls = new THREE.OrbitControls(camera, canvas);
    controls.enableDamping = false;
    controls.screenSpacePanning = true;
    controls.addEventListener('change', function () { render(); });

    // DOM
    var hint = el('div', {class: 'ge-hint'}, 'drag: orbit \u00b7 right-drag: pan \u00b7 wheel: zoom \u00b7 click a grasp');
    var title = el('div', {class: 'ge-vtitle'});
    var glyphScaleChosen = false;  // until the user picks a size, it follows the number of grasps
    var glyphScale = el('select', {'aria-label': 'grasp size', onchange: function () { glyphScaleChosen = true; rebuildGlyphs(); }},
      [['0.5', 'small'], ['1', 'medium'], ['2', 'large']].map(function (o) {
        return el('option', {value: o[0], selected: o[0] === '1'}, o[1] + ' grasps');
      }));
    var toolbar = el('div', {class: 'ge-toolbar'}, [
      el('button', {type: 'button', onclick: function () { fit(false); }}, 'Fit scene'),
      el('button', {type: 'button', onclick: function () { fit(true); }}, 'Fit part'),
      glyphScale]);
    var wrap = el('div', {class: 'ge-canvas-wrap'}, [canvas, title, hint]);
    var legend = el('div', {class: 'ge-legend'});
    var pick = el('div', {class: 'ge-pick'});
    var replayBox = el('div', {class: 'ge-replay'});
    append(root, [el('div', {class: 'ge-vmain'}, [wrap, toolbar]),
      el('aside', {class: 'ge-side'}, [legend, pick]), replayBox]);

    var taskCache = {};      // ti -> task scene
    var gripperCache = {};   // ti/name -> {ghost, replay}
    var st = null;           // the view shown: {ti, vi, view, ts, glyphs, shown[], selected, replay}

    var quiet = 0;  // > 0 while a view is being built: one render at the end
    function render() {
      if (quiet === 0) renderer.render(scene, camera);
    }
    v.render = render;

    v.resize = function () {
      var w = Math.max(320, wrap.clientWidth || 800);
      var h = Math.max(300, Math.min(560, Math.round(w * 0.56)));
      renderer.setSize(w, h, true);
      camera.aspect = w / h;
      camera.updateProjectionMatrix();
      render();
    };

    function taskScene(ti) {
      if (!taskCache[ti]) taskCache[ti] = buildTaskScene(data.tasks[ti], ti);
      return taskCache[ti];
    }
    function gripperOf(ti, name) {
      var key = ti + '/' + name;
      if (!gripperCache[key]) {
        var parts = (data.tasks[ti].gripper_parts || {})[name];
        gripperCache[key] = {ghost: buildGripper(parts, name, COLOUR.ghost, 0.35), replay: buildGripper(parts, name, COLOUR.gripper, 1)};
        gripperCache[key].ghost.group.visible = false;
        gripperCache[key].replay.group.visible = false;
      }
      return gripperCache[key];
    }

    v.show = function (ti, vi) {
      if (st && st.ti === ti && st.vi === vi) { v.resize(); return; }
      quiet += 1;
      try {
        build(ti, vi);
      } finally {
        quiet -= 1;
      }
      render();
    };

    function build(ti, vi) {
      if (st) teardown();
      var task = data.tasks[ti];
      var view = task.views[vi];
      var ts = taskScene(ti);
      var gr = gripperOf(ti, view.gripper);
      if (!(data.tasks[ti].gripper_parts || {})[view.gripper]) {
        reportError('tasks[' + ti + '].gripper_parts has no "' + view.gripper + '" (view ' + vi + ')');
      }
      scene.add(ts.group);
      scene.add(gr.ghost.group);
      scene.add(gr.replay.group);
      st = {ti: ti, vi: vi, view: view, ts: ts, gr: gr, glyphs: null, hidden: {}, selected: -1, replay: null};
      checkGrasps(view, ti, vi);
      if (!glyphScaleChosen) glyphScale.value = view.grasps.id.length > 1500 ? '0.5' : '1';
      title.textContent = (task.name || 'task ' + ti) + ' \u00b7 ' + view.gripper + ' \u00b7 seed ' + view.seed;
      rebuildGlyphs();
      buildLegend();
      showPick(-1);
      buildReplayList();
      body.dataset.geView = ti + '/' + vi;
      delete body.dataset.geReplay;
      delete body.dataset.geFrame;
      v.resize();
      fit(false);
    }

    function teardown() {
      stopReplay();
      scene.remove(st.ts.group);
      scene.remove(st.gr.ghost.group);
      scene.remove(st.gr.replay.group);
      st.gr.ghost.group.visible = false;
      disposeGlyphs();
      st = null;
    }

    function checkGrasps(view, ti, vi) {
      var g = view.grasps || {};
      var n = (g.id || []).length;
      var where = 'tasks[' + ti + '].views[' + vi + '].grasps';
      if ((g.X_WG || []).length !== 7 * n) throw new Error(where + ': X_WG has ' + (g.X_WG || []).length + ' numbers for ' + n + ' grasps (7 each)');
      ['width', 'verdict'].forEach(function (k) {
        if ((g[k] || []).length !== n) throw new Error(where + '.' + k + ' has ' + (g[k] || []).length + ' entries for ' + n + ' grasps');
      });
      for (var i = 0; i < n; i++) {
        var vd = g.verdict[i];
        if (!(vd >= 0 && vd < verdicts.length && vd === Math.floor(vd))) throw new Error(where + '.verdict[' + i + '] (' + vd + ') is not a verdict index');
      }
    }

    // ---- glyphs: per verdict one InstancedMesh of a unit box, three instances a grasp
    var unitBox = new THREE.BoxBufferGeometry(1, 1, 1);
    unitBox.computeBoundingSphere();
    var glyphMaterials = verdicts.map(function (vd) { return new THREE.MeshLambertMaterial({color: vd.colour}); });
    var highlight = new THREE.Group();
    // The selected grasp's glyph, drawn over everything so the crowd does not hide it.
    var highlightMaterial = new THREE.MeshBasicMaterial({color: COLOUR.highlight, depthTest: false, transparent: true, opacity: 0.95});
    for (var hk = 0; hk < 3; hk++) {
      var hm = new THREE.Mesh(unitBox, highlightMaterial);
      hm.renderOrder = 10;
      highlight.add(hm);
    }
    highlight.visible = false;
    scene.add(highlight);

    function glyphSize() {
      var w = (st.view.grasps.width || []).filter(isNum).sort(function (a, b) { return a - b; });
      var med = w.length ? w[Math.floor(w.length / 2)] : 0.04;
      med = Math.max(0.004, Math.min(med, 0.3));
      var L = 0.7 * med * Number(glyphScale.value);
      return {L: L, t: Math.max(L * 0.12, 0.0004)};
    }
    // Writes the three boxes of grasp i (two jaws at y = +-w/2 along z, a bar behind them)
    // as column-major 4x4 matrices X_WG * translate(c) * scale(s) into out[off..off+47].
    function glyphMatrices(i, size, grow, out, off) {
      var g = st.view.grasps, p = g.X_WG, o = 7 * i;
      var qw = p[o + 3], qx = p[o + 4], qy = p[o + 5], qz = p[o + 6];
      var qn = Math.sqrt(qw * qw + qx * qx + qy * qy + qz * qz) || 1;
      qw /= qn; qx /= qn; qy /= qn; qz /= qn;
      var r00 = 1 - 2 * (qy * qy + qz * qz), r01 = 2 * (qx * qy - qw * qz), r02 = 2 * (qx * qz + qw * qy);
      var r10 = 2 * (qx * qy + qw * qz), r11 = 1 - 2 * (qx * qx + qz * qz), r12 = 2 * (qy * qz - qw * qx);
      var r20 = 2 * (qx * qz - qw * qy), r21 = 2 * (qy * qz + qw * qx), r22 = 1 - 2 * (qx * qx + qy * qy);
      var w = isNum(g.width[i]) ? g.width[i] : 0;
      var L = size.L * grow, t = size.t * grow;
      var boxes = [[0, w / 2 + t / 2, -0.2 * L, t, t, L], [0, -w / 2 - t / 2, -0.2 * L, t, t, L],
        [0, 0, -0.7 * L, t, w + 2 * t, t]];
      for (var b = 0; b < 3; b++) {
        var c = boxes[b], k = off + 16 * b;
        out[k] = r00 * c[3]; out[k + 1] = r10 * c[3]; out[k + 2] = r20 * c[3]; out[k + 3] = 0;
        out[k + 4] = r01 * c[4]; out[k + 5] = r11 * c[4]; out[k + 6] = r21 * c[4]; out[k + 7] = 0;
        out[k + 8] = r02 * c[5]; out[k + 9] = r12 * c[5]; out[k + 10] = r22 * c[5]; out[k + 11] = 0;
        out[k + 12] = p[o] + r00 * c[0] + r01 * c[1] + r02 * c[2];
        out[k + 13] = p[o + 1] + r10 * c[0] + r11 * c[1] + r12 * c[2];
        out[k + 14] = p[o + 2] + r20 * c[0] + r21 * c[1] + r22 * c[2];
        out[k + 15] = 1;
      }
    }

    function disposeGlyphs() {
      if (!st || !st.glyphs) return;
      st.glyphs.meshes.forEach(function (m) { if (m) scene.remove(m); });
      st.glyphs = null;
    }

    function rebuildGlyphs() {
      if (!st) return;
      disposeGlyphs();
      var g = st.view.grasps;
      var n = g.id.length;
      var byVerdict = verdicts.map(function () { return []; });
      for (var i = 0; i < n; i++) byVerdict[g.verdict[i]].push(i);
      var size = glyphSize();
      var meshes = byVerdict.map(function (list, vd) {
        if (!list.length) return null;
        var inst = new THREE.InstancedMesh(unitBox, glyphMaterials[vd], 3 * list.length);
        var arr = inst.instanceMatrix.array;
        for (var j = 0; j < list.length; j++) glyphMatrices(list[j], size, 1, arr, 48 * j);
        inst.instanceMatrix.needsUpdate = true;
        inst.frustumCulled = false;  // r111 culls by the unit box's sphere, not the instances'
        inst.userData.grasps = list;
        inst.userData.verdict = vd;
        inst.visible = !st.hidden[vd] && !st.replay;
        scene.add(inst);
        return inst;
      });
      st.glyphs = {meshes: meshes, byVerdict: byVerdict, size: size};
      body.dataset.geGlyphs = String(n);
      placeHighlight();
      render();
    }

    function placeHighlight() {
      var i = st ? st.selected : -1;
      highlight.visible = i >= 0 && (!st.replay || st.replay.graspIndex === i);
      if (i < 0) return;
      var out = new Float32Array(48);
      glyphMatrices(i, st.glyphs.size, 1.25, out, 0);
      for (var k = 0; k < 3; k++) {
        var m = highlight.children[k];
        m.matrixAutoUpdate = false;
        m.matrix.fromArray(out, 16 * k);
      }
      highlight.updateMatrixWorld(true);
    }

    function buildLegend() {
      clear(legend);
      var counts = st.glyphs.byVerdict.map(function (l) { return l.length; });
      var total = st.view.grasps.id.length;
      var rows = verdicts.map(function (vd, k) {
        var box = el('input', {type: 'checkbox', checked: !st.hidden[k], disabled: counts[k] === 0,
          onchange: function () { st.hidden[k] = !box.checked; applyFilter(); }});
        box.dataset.verdict = vd.name;
        return el('label', {class: 'ge-lrow' + (counts[k] ? '' : ' ge-empty')}, [box,
          el('i', {class: 'ge-swatch', style: 'background:' + vd.colour}),
          el('span', {class: 'ge-lname'}, vd.name.replace(/_/g, ' ')),
          el('span', {class: 'ge-lcount'}, counts[k].toLocaleString('en-US'))]);
      });
      function setAll(on) {
        verdicts.forEach(function (vd, k) { st.hidden[k] = !on; });
        Array.prototype.forEach.call(legend.querySelectorAll('input'), function (b) { b.checked = on; });
        applyFilter();
      }
      append(legend, [el('h4', null, ['Verdicts ', el('span', {class: 'ge-lcount'}, total.toLocaleString('en-US') + ' grasps')]),
        el('div', {class: 'ge-lrows'}, rows),
        el('div', {class: 'ge-lbtns'}, [el('button', {type: 'button', onclick: function () { setAll(true); }}, 'all'),
          el('button', {type: 'button', onclick: function () { setAll(false); }}, 'none')])]);
    }

    function applyFilter() {
      st.glyphs.meshes.forEach(function (m, k) { if (m) m.visible = !st.hidden[k] && !st.replay; });
      render();
    }

    // ---- picking
    var raycaster = new THREE.Raycaster();
    var down = null;
    canvas.addEventListener('pointerdown', function (e) { down = {x: e.clientX, y: e.clientY}; });
    canvas.addEventListener('pointerup', function (e) {
      if (!down || !st || st.replay) return;
      var moved = Math.abs(e.clientX - down.x) + Math.abs(e.clientY - down.y);
      down = null;
      if (moved > 4 || e.button !== 0) return;
      var r = canvas.getBoundingClientRect();
      var ndc = new THREE.Vector2((e.clientX - r.left) / r.width * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1);
      showPick(pickAt(ndc, r));
    });

    // The grasp under the pointer: a ray hit on a glyph, else the nearest TCP within 8 px.
    function pickAt(ndc, rect) {
      raycaster.setFromCamera(ndc, camera);
      var visible = st.glyphs.meshes.filter(function (m) { return m && m.visible; });
      var hits = raycaster.intersectObjects(visible, false);
      if (hits.length) {
        var h = hits[0];
        return h.object.userData.grasps[Math.floor(h.instanceId / 3)];
      }
      var g = st.view.grasps, best = -1, bestD = 64, p = new THREE.Vector3();
      for (var k = 0; k < visible.length; k++) {
        var list = visible[k].userData.grasps;
        for (var j = 0; j < list.length; j++) {
          var i = list[j];
          p.set(g.X_WG[7 * i], g.X_WG[7 * i + 1], g.X_WG[7 * i + 2]).project(camera);
          if (p.z > 1) continue;
          var dx = (p.x - ndc.x) * rect.width / 2, dy = (p.y - ndc.y) * rect.height / 2;
          var d = dx * dx + dy * dy;
          if (d < bestD) { bestD = d; best = i; }
        }
      }
      return best;
    }

    function replayIndexOf(id) {
      return (st.view.replays || []).findIndex(function (r) { return r.grasp === id; });
    }

    function showPick(i) {
      st.selected = i;
      clear(pick);
      var ghost = st.gr.ghost.group;
      if (i < 0) {
        ghost.visible = false;
        placeHighlight();
        append(pick, [el('h4', null, 'Grasp'), el('p', {class: 'ge-note'}, 'Click a grasp to see its figures and the open gripper at its pose.')]);
        render();
        return;
      }
      var g = st.view.grasps;
      var X = g.X_WG.slice(7 * i, 7 * i + 7);
      setPose(ghost, X);
      ghost.visible = !st.replay;
      placeHighlight();
      var vd = verdicts[g.verdict[i]];
      var z = new THREE.Vector3(0, 0, 1).applyQuaternion(new THREE.Quaternion(X[4], X[5], X[6], X[3]).normalize());
      var val = function (k) { return g[k] ? g[k][i] : null; };
      var rows = [
        ['id', String(g.id[i])],
        ['verdict', [el('i', {class: 'ge-swatch', style: 'background:' + vd.colour}), vd.name.replace(/_/g, ' ')]],
        ['width', fmtMm(g.width[i])],
        ['epsilon', fmt(val('epsilon'))],
        ['slip', fmtMm(val('slip'))],
        ['interference', fmtMm(val('interference'))],
        ['TCP (mm)', [X[0], X[1], X[2]].map(function (c) { return (c * 1000).toFixed(1); }).join(', ')],
        ['approach', [z.x, z.y, z.z].map(function (c) { return c.toFixed(3); }).join(', ')]
      ];
      var note = val('note');
      if (note) rows.push(['note', note]);
      var k = replayIndexOf(g.id[i]);
      append(pick, [el('h4', null, 'Grasp ' + g.id[i]),
        el('table', {class: 'ge-kv'}, el('tbody', null, rows.map(function (r) {
          return el('tr', null, [el('th', null, r[0]), el('td', null, r[1])]);
        }))),
        el('div', {class: 'ge-lbtns'}, [
          k >= 0 ? el('button', {type: 'button', onclick: function () { v.loadReplay(k); v.setFrame(0); }}, 'Replay it') : null,
          el('button', {type: 'button', onclick: function () { showPick(-1); }}, 'Clear')])]);
      render();
    }

    // ---- fit the camera
    function fit(partOnly) {
      var box;
      if (partOnly && st.ts.bodies.part) {
        box = new THREE.Box3().setFromObject(st.ts.bodies.part);
        var sz = box.getSize(new THREE.Vector3());
        box.expandByScalar(0.15 * Math.max(sz.x, sz.y, sz.z));
      } else {
        box = st.ts.box.clone();
        var g = st.view.grasps, n = g.id.length, p = new THREE.Vector3();
        for (var i = 0; i < n; i++) box.expandByPoint(p.set(g.X_WG[7 * i], g.X_WG[7 * i + 1], g.X_WG[7 * i + 2]));
      }
      var sphere = box.getBoundingSphere(new THREE.Sphere());
      var r = Math.max(sphere.radius, 0.01);
      var fov = camera.fov * Math.PI / 180;
      var dist = r / Math.sin(Math.min(fov, fov * camera.aspect) / 2) * 1.05;
      var dir = new THREE.Vector3(0.9, -1.4, 0.85).normalize();
      camera.position.copy(sphere.center).addScaledVector(dir, dist);
      camera.near = dist / 200;
      camera.far = dist * 50;
      camera.updateProjectionMatrix();
      controls.target.copy(sphere.center);
      controls.update();
      render();
    }

    // ---- replays
    var rp = {list: null, controls: null, play: null, slider: null, time: null, speed: null, status: null, raf: 0, last: 0, clock: 0};

    function buildReplayList() {
      clear(replayBox);
      var reps = st.view.replays || [];
      if (!reps.length) {
        append(replayBox, [el('h4', null, 'Replays'), el('p', {class: 'ge-note'}, 'This view has no replays.')]);
        return;
      }
      var g = st.view.grasps;
      rp.list = el('tbody', null, reps.map(function (r, k) {
        var vd = verdicts[r.verdict] || {name: String(r.verdict), colour: '#000'};
        var sv = verdicts[r.stored_verdict] || {name: String(r.stored_verdict)};
        var check = r.matches ? el('span', {class: 'ge-ok'}, '\u2713 reproduces the stored verdict') :
          el('span', {class: 'ge-warn'}, '\u26a0 differs from the stored verdict (' + sv.name.replace(/_/g, ' ') + ')');
        var frames = (r.frames || []).length;
        var dur = frames ? r.frames[frames - 1][0] - r.frames[0][0] : 0;
        var row = el('tr', {class: 'ge-rrow', tabindex: 0, onclick: function () { v.loadReplay(k); v.setFrame(0); },
          onkeydown: function (e) { if (e.key === 'Enter') { v.loadReplay(k); v.setFrame(0); } }}, [
          el('td', null, String(k)),
          el('td', null, String(r.grasp)),
          el('td', null, [el('i', {class: 'ge-swatch', style: 'background:' + vd.colour}), vd.name.replace(/_/g, ' ')]),
          el('td', null, check),
          el('td', {class: 'num'}, frames + ' frames, ' + dur.toFixed(2) + ' s'),
          el('td', {class: 'ge-rnote'}, r.note || '')]);
        return row;
      }));
      rp.play = el('button', {type: 'button', class: 'ge-play', disabled: true, onclick: function () { togglePlay(); }}, '\u25b6 play');
      rp.slider = el('input', {type: 'range', min: 0, max: 0, value: 0, step: 1, disabled: true, 'aria-label': 'frame',
        oninput: function () { pause(); v.setFrame(Number(rp.slider.value)); }});
      rp.time = el('span', {class: 'ge-time'}, 'no replay loaded');
      rp.speed = el('select', {'aria-label': 'speed'}, [['0.1', '0.1\u00d7'], ['0.25', '0.25\u00d7'], ['0.5', '0.5\u00d7'], ['1', '1\u00d7']].map(function (o) {
        return el('option', {value: o[0], selected: o[0] === '0.25'}, o[1]);
      }));
      rp.stop = el('button', {type: 'button', disabled: true, onclick: function () { stopReplay(); render(); }}, 'close replay');
      rp.status = el('div', {class: 'ge-rstatus'});
      append(replayBox, [el('h4', null, 'Replays (' + reps.length + ')'),
        el('table', {class: 'ge-table ge-replays'}, [el('thead', null, el('tr', null,
          ['#', 'grasp', 'verdict', 'check', 'length', 'note'].map(function (h) { return el('th', null, h); }))), rp.list]),
        rp.status,
        el('div', {class: 'ge-rcontrols'}, [rp.play, rp.slider, rp.time, rp.speed, rp.stop])]);
    }

    // Loads replay k of the view: the bodies it lists follow its frames; the glyphs hide.
    v.loadReplay = function (k) {
      stopReplay();
      var r = st.view.replays[k];
      var where = 'tasks[' + st.ti + '].views[' + st.vi + '].replays[' + k + ']';
      var objs = (r.bodies || []).map(function (b) {
        var m = /^gripper:(\d+)$/.exec(b);
        var o = m ? st.gr.replay.meshes[+m[1]] : st.ts.bodies[b];
        if (!o) throw new Error(where + ': body "' + b + '" is not in the scene (part, neighbour:K, gripper:K)');
        return o;
      });
      var frames = r.frames || [];
      if (!frames.length) throw new Error(where + ' has no frames');
      frames.forEach(function (f, i) {
        if (f.length !== 1 + 7 * objs.length) throw new Error(where + '.frames[' + i + '] has ' + f.length + ' numbers, not 1 + 7 x ' + objs.length + ' bodies');
      });
      var g = st.view.grasps;
      st.replay = {k: k, r: r, objs: objs, frame: 0, playing: false, graspIndex: g.id.indexOf(r.grasp)};
      st.gr.replay.group.visible = true;
      st.gr.replay.group.position.set(0, 0, 0);
      st.gr.replay.group.quaternion.set(0, 0, 0, 1);
      st.gr.ghost.group.visible = false;
      if (st.replay.graspIndex >= 0) st.selected = st.replay.graspIndex;
      placeHighlight();
      applyFilter();
      Array.prototype.forEach.call(rp.list.children, function (tr, i) { tr.classList.toggle('ge-active', i === k); });
      rp.play.disabled = rp.slider.disabled = rp.stop.disabled = false;
      rp.slider.max = String(frames.length - 1);
      clear(rp.status);
      var vd = verdicts[r.verdict] || {name: String(r.verdict)};
      append(rp.status, [el('strong', null, 'Replay ' + k + ' of grasp ' + r.grasp + ': ' + vd.name.replace(/_/g, ' ')),
        r.matches ? el('span', {class: 'ge-ok'}, ' \u2713 reproduces the stored verdict') :
          el('span', {class: 'ge-warn'}, ' \u26a0 the stored verdict was ' + ((verdicts[r.stored_verdict] || {}).name || r.stored_verdict) + '; this replay does not reproduce it'),
        r.note ? el('span', {class: 'ge-rnote'}, ' \u2014 ' + r.note) : null]);
      body.dataset.geReplay = st.ti + '/' + st.vi + '/' + k;
      if (st.selected >= 0) showPickKeepReplay();
    };
    function showPickKeepReplay() {
      var keep = st.replay;
      showPick(st.selected);
      st.replay = keep;
      st.gr.ghost.group.visible = false;
      placeHighlight();
    }

    v.setFrame = function (f) {
      if (!st || !st.replay) return;
      var frames = st.replay.r.frames;
      f = Math.max(0, Math.min(frames.length - 1, Math.round(f)));
      st.replay.frame = f;
      var row = frames[f];
      st.replay.objs.forEach(function (o, i) {
        o.position.set(row[1 + 7 * i], row[2 + 7 * i], row[3 + 7 * i]);
        o.quaternion.set(row[5 + 7 * i], row[6 + 7 * i], row[7 + 7 * i], row[4 + 7 * i]).normalize();
      });
      rp.slider.value = String(f);
      var t0 = frames[0][0], tEnd = frames[frames.length - 1][0];
      rp.time.textContent = 't = ' + (row[0] - t0).toFixed(3) + ' s of ' + (tEnd - t0).toFixed(3) + ' s \u00b7 frame ' + (f + 1) + ' of ' + frames.length;
      body.dataset.geFrame = String(f);
      render();
    };

    function togglePlay() {
      if (!st.replay) return;
      if (st.replay.playing) { pause(); return; }
      var frames = st.replay.r.frames;
      if (st.replay.frame >= frames.length - 1) v.setFrame(0);
      st.replay.playing = true;
      rp.play.textContent = '\u275a\u275a pause';
      rp.clock = frames[st.replay.frame][0];
      rp.last = performance.now();
      rp.raf = requestAnimationFrame(tick);
    }
    function tick(now) {
      if (!st || !st.replay || !st.replay.playing) return;
      var frames = st.replay.r.frames;
      rp.clock += (now - rp.last) / 1000 * Number(rp.speed.value);
      rp.last = now;
      var f = st.replay.frame;
      while (f < frames.length - 1 && frames[f + 1][0] <= rp.clock) f++;
      v.setFrame(f);
      if (f >= frames.length - 1) { pause(); return; }
      rp.raf = requestAnimationFrame(tick);
    }
    function pause() {
      if (st && st.replay) st.replay.playing = false;
      cancelAnimationFrame(rp.raf);
      if (rp.play) rp.play.textContent = '\u25b6 play';
    }
    // Ends the replay: every body back where the scene puts it, the glyphs back.
    function stopReplay() {
      if (!st || !st.replay) return;
      pause();
      Object.keys(st.ts.rest).forEach(function (b) { setPose(st.ts.bodies[b], st.ts.rest[b]); });
      st.gr.replay.meshes.forEach(function (m, k) {
        var parts = data.tasks[st.ti].gripper_parts[st.view.gripper];
        setPose(m, parts[k].X_G);
      });
      st.gr.replay.group.visible = false;
      st.replay = null;
      if (rp.list) {
        Array.prototype.forEach.call(rp.list.children, function (tr) { tr.classList.remove('ge-active'); });
        rp.play.disabled = rp.slider.disabled = rp.stop.disabled = true;
        rp.time.textContent = 'no replay loaded';
        clear(rp.status);
      }
      delete body.dataset.geReplay;
      delete body.dataset.geFrame;
      applyFilter();
      if (st.selected >= 0) showPick(st.selected);
    }

    return v;
  }

  // ---------------------------------------------------------------- start
  function start() {
    try {
      main();
    } catch (e) {
      reportError('The report could not be built: ' + (e && e.message ? e.message : e));
      if (e && e.stack && typeof console !== 'undefined') console.error(e.stack);
      return;
    }
    if (errorCount === 0) {
      body.dataset.geReady = '1';
      body.dataset.geReadyMs = String(Math.round(performance.now()));
    }
  }
  start();
})();
