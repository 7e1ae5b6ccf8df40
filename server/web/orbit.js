// Orbiting the camera around the scene with the mouse or the keyboard. It starts from the
// view a request without a camera gets (the scene's `view`), so the first move continues
// from the picture on screen; until then the request names no camera at all.

const degree = Math.PI / 180;
const limit = 85 * degree;  // short of the poles, where "up" would be the view direction

export class Orbit {
  constructor() {
    this.setScene(null);
  }

  // `record`: the scene's JSON (GET /v1/scenes/{id}): its view, else its bounds.
  setScene(record) {
    this.record = record;
    const view = record?.view ?? framing(record?.bounds);
    const offset = view.position.map((p, i) => p - view.target[i]);
    this.target = view.target;
    this.distance = Math.hypot(...offset) || 1;
    this.azimuth = Math.atan2(offset[0], offset[2]);
    this.elevation = Math.asin(Math.max(-1, Math.min(1, offset[1] / this.distance)));
    this.yfov = view.yfov_deg ?? 40;
    this.zoom = 1;
    this.moved = false;
  }

  turn(dAzimuth, dElevation) {
    this.azimuth -= dAzimuth;
    this.elevation = Math.max(-limit, Math.min(limit, this.elevation + dElevation));
    this.moved = true;
  }

  scale(factor) {
    this.zoom = Math.max(0.1, Math.min(10, this.zoom * factor));
    this.moved = true;
  }

  // The request's `camera`, or undefined while the scene's own view is on show.
  camera() {
    if (!this.moved) return undefined;
    const d = this.distance * this.zoom;
    const c = Math.cos(this.elevation);
    const dir = [c * Math.sin(this.azimuth), Math.sin(this.elevation), c * Math.cos(this.azimuth)];
    return {
      position: dir.map((v, i) => this.target[i] + d * v),
      target: this.target,
      up: [0, 1, 0],
      yfov_deg: this.yfov,
    };
  }

  describe() {
    if (!this.moved) return 'The scene\'s view.';
    const deg = (r) => Math.round(r / degree);
    return `Azimuth ${deg(this.azimuth)}°, elevation ${deg(this.elevation)}°, zoom ${this.zoom.toFixed(2)}×.`;
  }
}

// The service's automatic view (api/named_view.cpp, three-quarter at aspect 1), for scene
// records that carry no view.
function framing(bounds) {
  if (!bounds) return { position: [0, 1.2, 5], target: [0, 0.5, 0], yfov_deg: 40 };
  const centre = bounds.min.map((lo, i) => 0.5 * (lo + bounds.max[i]));
  const radius = Math.max(0.5 * Math.hypot(...bounds.max.map((hi, i) => hi - bounds.min[i])), 1e-9);
  const distance = 1.1 * radius / Math.sin(20 * degree);
  const from = [0.55, 0.35, 0.75];
  const n = Math.hypot(...from);
  return { position: centre.map((c, i) => c + distance * from[i] / n), target: centre, yfov_deg: 40 };
}

// Drag, wheel and keys on `element` move `orbit`; `changed` runs when a move is complete
// (the button released, the wheel at rest, a key pressed), `moving` while a drag goes on.
export function attachOrbit(element, orbit, changed, moving) {
  let drag = null;
  let wheelTimer = 0;
  element.addEventListener('pointerdown', (event) => {
    if (event.button !== 0) return;
    drag = { x: event.clientX, y: event.clientY };
    element.setPointerCapture(event.pointerId);
    event.preventDefault();
  });
  element.addEventListener('pointermove', (event) => {
    if (!drag) return;
    const scale = 2 * Math.PI / Math.max(element.clientWidth, 1);  // a full turn across the image
    orbit.turn((event.clientX - drag.x) * scale, (event.clientY - drag.y) * scale);
    drag = { x: event.clientX, y: event.clientY };
    moving();
  });
  const release = () => {
    if (!drag) return;
    drag = null;
    changed();
  };
  element.addEventListener('pointerup', release);
  element.addEventListener('pointercancel', release);
  element.addEventListener('wheel', (event) => {
    event.preventDefault();
    orbit.scale(Math.exp(Math.sign(event.deltaY) * 0.1));
    moving();
    clearTimeout(wheelTimer);
    wheelTimer = setTimeout(changed, 300);
  }, { passive: false });
  element.addEventListener('keydown', (event) => {
    const step = 15 * degree;
    const moves = {
      ArrowLeft: () => orbit.turn(-step, 0),
      ArrowRight: () => orbit.turn(step, 0),
      ArrowUp: () => orbit.turn(0, step),
      ArrowDown: () => orbit.turn(0, -step),
      '+': () => orbit.scale(1 / 1.15),
      '=': () => orbit.scale(1 / 1.15),
      '-': () => orbit.scale(1.15),
      '0': () => orbit.setScene(orbit.record),
      Home: () => orbit.setScene(orbit.record),
    };
    const move = moves[event.key];
    if (!move) return;
    event.preventDefault();
    move();
    moving();
    changed();
  });
}
