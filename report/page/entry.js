/* entry.js - the charts of an entry report (in the tournament page, one per
 * entrant, drawn when its section is opened; and in `tow report`): the
 * entry's own body held still and moved at constant speed under full
 * excitation, and the sensitivity of its margin to its design parameters.
 * Drawn with the shared chart module (chart.js). */
var TowEntry = (function () {
  'use strict';
  var C1 = '#1f5fbf', C2 = '#7a3fb0', CF = '#2a8a3a';

  function draw(container, e) {
    var r = e.report;
    if (!r || container.getAttribute('data-drawn')) return;
    container.setAttribute('data-drawn', '1');
    var w = TowChart.layout(container, 330), h = 220;
    function chart(spec) { spec.width = w; spec.height = h; return TowChart.draw(container, spec); }
    /* A run that made no force says why (study/: where its fiber was), under its chart. */
    function why(text) {
      if (!text) return;
      var p = document.createElement('p');
      p.className = 'note why';
      p.textContent = text;
      container.appendChild(p);
    }
    var fal = e.fal;
    if (r.iso) {
      var pts = [];
      if (isFinite(r.iso.t90) && !r.iso.why) pts.push({ x: r.iso.t90, y: 0.9 * r.iso.ref, label: 't90 = ' + (1000 * r.iso.t90).toFixed(0) + ' ms', color: '#b00' });
      chart({ title: 'Isometric: tendon force, block held at x = 0', xLabel: 't (s)', yLabel: 'force (N)', yInclude: [0], xTight: true,
              series: [{ name: 'active (passive force off)', x: r.iso.t, y: r.iso.f, color: C1 }], points: pts });
      why(r.iso.why && 'Isometric: ' + r.iso.why);
    }
    if (r.isok) {
      var p2 = [];
      if (isFinite(r.isok.peak_t) && !r.isok.why) p2.push({ x: r.isok.peak_t, y: r.isok.peak_f, label: 'peak ' + r.isok.peak_f.toFixed(1) + ' N at ' + r.isok.peak_t.toFixed(3) + ' s', color: '#b00' });
      chart({ title: 'Isokinetic: tendon force, shortening at 0.1 m/s', xLabel: 't (s)', yLabel: 'force (N)', yInclude: [0], xTight: true,
              series: [{ name: 'active (passive force off)', x: r.isok.t, y: r.isok.f, color: C2 }], points: p2 });
      why(r.isok.why && 'Isokinetic: ' + r.isok.why);
    }
    if (r.iso && r.isok) {
      chart({ title: 'Fiber length / l0 in both experiments', xLabel: 't (s)', yLabel: 'l / l0', xTight: true,
              yInclude: fal ? [fal[0], 1.2] : [1],
              bands: fal ? [{ y0: fal[0], y1: fal[1], label: 'active force possible', color: '#e7f3e4' }] : [],
              hlines: [{ y: 1, label: 'l0' }],
              series: [{ name: 'isometric', x: r.iso.t, y: r.iso.l, color: C1 }, { name: 'isokinetic', x: r.isok.t, y: r.isok.l, color: C2 }] });
    }
    (r.sweeps || []).forEach(function (s) {
      chart({ title: 'Sensitivity to ' + s.param, xLabel: s.param + ' (' + s.unit + ')',
              yLabel: 'margin (mm)', yInclude: [0],
              hlines: [{ y: 0, label: 'above 0: the entry wins' }],
              series: [{ name: 'margin against ' + r.opponent + ', ' + s.coupled, x: s.values, y: s.margin_mm, color: CF, markers: true, breaks: s.breaks }],
              points: [{ x: s.submitted, y: s.submitted_mm, label: 'as submitted', color: '#b00' }] });
    });
  }
  return { draw: draw };
})();
