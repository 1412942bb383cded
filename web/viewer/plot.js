// SPDX-License-Identifier: BSD-3-Clause
// The FE/BE timing plot: the last frames' times as lines on a 2D canvas.

export class TimingPlot {
  constructor(canvas, series, capacity = 400) {
    this.canvas = canvas;
    this.series = series;  // [{name, color}]
    this.capacity = capacity;
    this.values = Object.fromEntries(series.map((s) => [s.name, []]));
    this.dirty = true;
  }
  push(name, value) {
    const v = this.values[name];
    v.push(Number.isFinite(value) ? value : NaN);
    if (v.length > this.capacity) v.shift();
    this.dirty = true;
  }
  draw() {
    if (!this.dirty) return;
    this.dirty = false;
    const g = this.canvas.getContext('2d');
    const w = this.canvas.width, h = this.canvas.height, pad = 28;
    g.clearRect(0, 0, w, h);
    let max = 1;
    for (const s of this.series) for (const v of this.values[s.name]) if (v > max) max = v;
    max = Math.ceil(max * 1.1);
    g.strokeStyle = '#2a323c'; g.fillStyle = '#8c9bab'; g.font = '11px sans-serif';
    for (let i = 0; i <= 4; ++i) {
      const y = h - pad + (-(h - 2 * pad) * i) / 4;
      g.beginPath(); g.moveTo(pad, y); g.lineTo(w - 4, y); g.stroke();
      g.fillText(((max * i) / 4).toFixed(0), 2, y + 4);
    }
    for (const s of this.series) {
      const v = this.values[s.name];
      g.strokeStyle = s.color; g.lineWidth = 1.5; g.beginPath();
      let started = false;
      v.forEach((value, i) => {
        if (!Number.isFinite(value)) { started = false; return; }
        const x = pad + ((w - pad - 4) * i) / (this.capacity - 1);
        const y = h - pad - ((h - 2 * pad) * value) / max;
        if (started) g.lineTo(x, y); else g.moveTo(x, y);
        started = true;
      });
      g.stroke();
    }
    g.fillStyle = '#8c9bab';
    g.fillText('last ' + this.capacity + ' frames', w - 110, h - 8);
  }
}
