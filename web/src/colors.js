// SPDX-License-Identifier: MPL-2.0
// Colour ramps (piecewise linear through a few stops) and sRGB helpers.

// Perceptually ordered stops, dark blue -> teal -> yellow (viridis-like), for distortion.
export const DISTORTION_STOPS = [
  [0.0, [68, 1, 84]], [0.25, [59, 82, 139]], [0.5, [33, 145, 140]],
  [0.75, [94, 201, 98]], [1.0, [253, 231, 37]],
];
// Cool -> hot, for local asymmetry and membership heat maps (low values stay light).
export const HEAT_STOPS = [
  [0.0, [49, 84, 164]], [0.3, [116, 173, 209]], [0.5, [240, 240, 200]],
  [0.75, [244, 140, 60]], [1.0, [165, 0, 38]],
];

/** RGB bytes of t in [0, 1] on a ramp. */
export function ramp(stops, t) {
  if (!(t >= 0)) t = 0;
  if (t > 1) t = 1;
  for (let i = 1; i < stops.length; ++i) {
    if (t <= stops[i][0]) {
      const [t0, c0] = stops[i - 1];
      const [t1, c1] = stops[i];
      const s = (t - t0) / (t1 - t0 || 1);
      return c0.map((c, k) => Math.round(c + s * (c1[k] - c)));
    }
  }
  return stops[stops.length - 1][1].slice();
}

export function css(rgb) {
  return `rgb(${rgb[0]},${rgb[1]},${rgb[2]})`;
}

/** CSS linear-gradient of a ramp, left to right. */
export function gradient(stops) {
  const parts = [];
  for (let i = 0; i <= 10; ++i) parts.push(`${css(ramp(stops, i / 10))} ${i * 10}%`);
  return `linear-gradient(to right, ${parts.join(', ')})`;
}

// Vertex colours are given as sRGB bytes; three.js shades in linear space.
const LINEAR = new Float32Array(256);
for (let i = 0; i < 256; ++i) {
  const c = i / 255;
  LINEAR[i] = c <= 0.04045 ? c / 12.92 : Math.pow((c + 0.055) / 1.055, 2.4);
}
export function srgbByteToLinear(b) {
  return LINEAR[b];
}

/** A distinct hue per group element (Cayley table cells). */
export function elementColor(k, n) {
  const h = Math.round((360 * k) / Math.max(1, n));
  return `hsl(${h}, 65%, ${k === 0 ? 96 : 82}%)`;
}

/** RGB bytes of region label k: hues a golden angle apart, so neighbouring labels differ. */
export function labelColor(k) {
  const hue = ((k * 137.508) % 360) / 60;
  const s = 0.62, l = 0.56;
  const c = (1 - Math.abs(2 * l - 1)) * s;
  const x = c * (1 - Math.abs((hue % 2) - 1));
  const [r, g, b] = hue < 1 ? [c, x, 0] : hue < 2 ? [x, c, 0] : hue < 3 ? [0, c, x]
    : hue < 4 ? [0, x, c] : hue < 5 ? [x, 0, c] : [c, 0, x];
  const m = l - c / 2;
  return [r, g, b].map((t) => Math.round(255 * (t + m)));
}
