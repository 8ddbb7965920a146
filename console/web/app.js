// The intentguide console page: draws the state the server pushes (world frame, z up, metres)
// and sends the operator's input. Everything physical runs in C++ (the session core at 1 kHz);
// this page only turns pointer, keyboard and gamepad into a target and a clutch.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const $ = (id) => document.getElementById(id);
const token = new URLSearchParams(location.search).get('token');
const ig = window.ig = { state: null, states: 0, stateTimes: [], rtts: [], errors: [], recorded: [], id: -1, controller: -1, connected: false };

// ---- the 3D view -------------------------------------------------------------------------
const view = $('view');
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
view.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x1d2025);
const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 20);
camera.up.set(0, 0, 1);
camera.position.set(-0.9, -1.1, 1.0);
const orbit = new OrbitControls(camera, renderer.domElement);
orbit.target.set(0.45, 0, 0.1);
orbit.update();
scene.add(new THREE.HemisphereLight(0xffffff, 0x333344, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.5);
sun.position.set(1, -1, 2);
scene.add(sun);

const table = new THREE.Mesh(new THREE.BoxGeometry(0.9, 1.2, 0.02), new THREE.MeshStandardMaterial({ color: 0x6b5a45 }));
table.position.set(0.5, 0, -0.01);
scene.add(table);
const grid = new THREE.GridHelper(1.2, 12, 0x555555, 0x444444);
grid.rotation.x = Math.PI / 2;  // GridHelper lies in x-z; the table is x-y (z up)
grid.position.set(0.5, 0, 0.0005);
scene.add(grid);

const objectMeshes = [];
const objectGeometry = new THREE.BoxGeometry(0.05, 0.05, 0.1);
const goalRing = new THREE.Mesh(new THREE.TorusGeometry(0.06, 0.006, 8, 32), new THREE.MeshBasicMaterial({ color: 0x4da3ff }));
const promptRing = new THREE.Mesh(new THREE.TorusGeometry(0.075, 0.008, 8, 32), new THREE.MeshBasicMaterial({ color: 0xffd34d }));
scene.add(goalRing, promptRing);

const linkMaterial = new THREE.MeshStandardMaterial({ color: 0x9aa7b8, metalness: 0.3, roughness: 0.5 });
const links = [];
const up = new THREE.Vector3(0, 1, 0);
function setCapsule(mesh, a, b, r) {
  const va = new THREE.Vector3(...a), vb = new THREE.Vector3(...b);
  const len = Math.max(va.distanceTo(vb), 1e-4);
  mesh.position.copy(va).add(vb).multiplyScalar(0.5);
  mesh.quaternion.setFromUnitVectors(up, vb.clone().sub(va).normalize());
  mesh.scale.set(r, len, r);
}
const ee = new THREE.Mesh(new THREE.SphereGeometry(0.012), new THREE.MeshBasicMaterial({ color: 0xffffff }));
const pointer = new THREE.Mesh(new THREE.SphereGeometry(0.015), new THREE.MeshBasicMaterial({ color: 0xff5fd2, transparent: true, opacity: 0.7 }));
const pointerLine = new THREE.Line(new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(), new THREE.Vector3()]),
                                   new THREE.LineDashedMaterial({ color: 0xff5fd2, dashSize: 0.01, gapSize: 0.01 }));
scene.add(ee, pointer, pointerLine);
const arrow = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 0.1, 0x33ff99, 0.03, 0.02);
arrow.visible = false;
scene.add(arrow);
ig.arrow = arrow;
// Screen position (CSS px) of a world point: for tests and tools driving the page.
ig.project = (x, y, z) => {
  const v = new THREE.Vector3(x, y, z).project(camera);
  const r = renderer.domElement.getBoundingClientRect();
  return [r.left + ((v.x + 1) / 2) * r.width, r.top + ((1 - v.y) / 2) * r.height];
};

function resize() {
  const w = view.clientWidth, h = view.clientHeight;
  renderer.setSize(w, h);
  camera.aspect = w / Math.max(h, 1);
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', resize);
resize();
$('topview').onclick = () => {
  camera.position.set(0.5, -0.0001, 2.0);
  orbit.target.set(0.5, 0, 0);
  orbit.update();
};

// ---- input: a target (world) and a clutch ------------------------------------------------
const input = { target: [0.45, 0, 0.25], clutch: false, height: 0.25, seq: 0, havePointer: false };
ig.input = input;
const keys = new Set();
const raycaster = new THREE.Raycaster();
function pointAt(clientX, clientY) {
  const r = renderer.domElement.getBoundingClientRect();
  const ndc = new THREE.Vector2(((clientX - r.left) / r.width) * 2 - 1, -((clientY - r.top) / r.height) * 2 + 1);
  raycaster.setFromCamera(ndc, camera);
  const plane = new THREE.Plane(new THREE.Vector3(0, 0, 1), -input.height);
  const hit = new THREE.Vector3();
  if (raycaster.ray.intersectPlane(plane, hit)) {
    input.target = [hit.x, hit.y, input.height];
    input.havePointer = true;
  }
}
let shiftDragY = null;
renderer.domElement.addEventListener('pointermove', (e) => {
  if (e.shiftKey && e.buttons) {
    if (shiftDragY !== null) setHeight(input.height + (shiftDragY - e.clientY) * 0.002);
    shiftDragY = e.clientY;
    return;
  }
  shiftDragY = null;
  if (input.clutch || !input.havePointer) pointAt(e.clientX, e.clientY);
  else pointAt(e.clientX, e.clientY);
});
renderer.domElement.addEventListener('wheel', (e) => {
  if (!input.clutch) return;  // released: the wheel zooms the view
  e.preventDefault();
  e.stopPropagation();
  setHeight(input.height - Math.sign(e.deltaY) * 0.01);
}, { passive: false, capture: true });
function setHeight(h) {
  input.height = Math.min(0.6, Math.max(0.02, h));
  input.target[2] = input.height;
}
function setClutch(on) {
  if (on === input.clutch) return;
  input.clutch = on;
  orbit.enabled = !on;
  if (on && !input.havePointer && ig.state) input.target = [...ig.state.ee];
  sendInput();
}
window.addEventListener('keydown', (e) => {
  if (e.target.tagName === 'INPUT' || e.target.tagName === 'SELECT') return;
  keys.add(e.code);
  if (e.code === 'Space') { e.preventDefault(); setClutch(true); }
});
window.addEventListener('keyup', (e) => {
  keys.delete(e.code);
  if (e.code === 'Space') { e.preventDefault(); setClutch(false); }
});
window.addEventListener('blur', () => { keys.clear(); setClutch(false); });

function pollKeysAndGamepad(dt) {
  const v = 0.3 * dt;  // m per frame at 0.3 m/s
  const t = input.target;
  if (keys.has('KeyW') || keys.has('ArrowUp')) t[0] += v;
  if (keys.has('KeyS') || keys.has('ArrowDown')) t[0] -= v;
  if (keys.has('KeyA') || keys.has('ArrowLeft')) t[1] += v;
  if (keys.has('KeyD') || keys.has('ArrowRight')) t[1] -= v;
  if (keys.has('KeyQ')) setHeight(input.height + v);
  if (keys.has('KeyE')) setHeight(input.height - v);
  for (const pad of navigator.getGamepads ? navigator.getGamepads() : []) {
    if (!pad) continue;
    const dead = (x) => (Math.abs(x) < 0.15 ? 0 : x);
    t[0] -= dead(pad.axes[1] || 0) * v;
    t[1] -= dead(pad.axes[0] || 0) * v;
    const lt = pad.buttons[6] ? pad.buttons[6].value : 0, rt = pad.buttons[7] ? pad.buttons[7].value : 0;
    setHeight(input.height + (rt - lt) * v);
    setClutch(!!(pad.buttons[0] && pad.buttons[0].pressed) || keys.has('Space'));
    const f = ig.state ? ig.state.force_n : 0;
    if (f > 0.05 && pad.vibrationActuator && pad.vibrationActuator.playEffect)
      pad.vibrationActuator.playEffect('dual-rumble', { duration: 40, strongMagnitude: Math.min(1, f / 12), weakMagnitude: 0 }).catch(() => {});
  }
  t[0] = Math.min(1.0, Math.max(-0.2, t[0]));
  t[1] = Math.min(0.8, Math.max(-0.8, t[1]));
}

// ---- the WebSocket (in socket-worker.js) --------------------------------------------------
const socket = new Worker('socket-worker.js');
function send(obj) { socket.postMessage({ cmd: 'send', msg: obj }); }
function sendInput() {
  if (ig.controller !== ig.id) return;
  send({ type: 'input', seq: ++input.seq, target: input.target.map((x) => Math.round(x * 1e5) / 1e5), clutch: input.clutch });
}
ig.send = send;
socket.onmessage = (e) => {
  const d = e.data;
  if (d.event === 'open') { ig.connected = true; $('status').textContent = 'connected'; $('status').className = 'ok'; return; }
  if (d.event === 'close') {
    ig.connected = false;
    $('status').textContent = 'disconnected — retrying'; $('status').className = 'bad';
    setTimeout(connect, 1000);
    return;
  }
  const m = d.msg;
  if (d.rtt !== null) { ig.rtts.push(d.rtt); if (ig.rtts.length > 2000) ig.rtts.shift(); }
  if (m.type === 'state') onState(m, d.at);
  else if (m.type === 'welcome') { ig.id = m.id; ig.controller = m.controller; $('scene').value = m.scene; updateRole(); }
  else if (m.type === 'error') { ig.errors.push(m.message); log(`server: ${m.message}`); }
  else if (m.type === 'recorded') { ig.recorded.push(m.file); log(`recorded ${m.file}`); }
};
function connect() {
  const proto = location.protocol === 'https:' ? 'wss' : 'ws';
  socket.postMessage({ cmd: 'connect', url: `${proto}://${location.host}/ws${token ? `?token=${encodeURIComponent(token)}` : ''}` });
}
function log(text) {
  const el = $('log');
  el.textContent = (text + '\n' + el.textContent).slice(0, 2000);
}
function updateRole() {
  const mine = ig.controller === ig.id;
  $('role').textContent = mine ? 'you have control' : ig.controller < 0 ? 'nobody has control' : `watching (client ${ig.controller} has control)`;
  $('control').textContent = mine ? 'release control' : 'request control';
}
$('control').onclick = () => send({ type: 'control', action: ig.controller === ig.id ? 'release' : 'request' });
$('guidance').onchange = (e) => send({ type: 'settings', guidance: e.target.checked });
$('gain').oninput = (e) => { $('gainv').textContent = Number(e.target.value).toFixed(1); send({ type: 'settings', gain: Number(e.target.value) }); };
const sendTask = () => send({ type: 'task', scene: $('moving').checked ? 'dynamic' : $('scene').value,
                              objects: Math.min(7, Math.max(1, Number($('objects').value) || 4)) });
$('scene').onchange = sendTask;
$('objects').onchange = sendTask;
$('moving').onchange = sendTask;
$('reset').onclick = () => send({ type: 'reset' });

// ---- drawing the state -------------------------------------------------------------------
const history = [];  // [t, p0, p1, ...]
const palette = ['#ff6b6b', '#4da3ff', '#ffd34d', '#7fd67f', '#c38bff', '#ff9f43', '#5fe0d2'];
function onState(s, at) {
  ig.state = s;
  ig.states++;
  ig.stateTimes.push(at);  // arrival (worker clock)
  if (ig.stateTimes.length > 300) ig.stateTimes.shift();
  if (s.controller !== ig.controller) { ig.controller = s.controller; updateRole(); }
  history.push([s.t, ...s.p]);
  while (history.length && s.t - history[0][0] > 5) history.shift();
}
function render() {
  const s = ig.state;
  if (!s) return;
  while (objectMeshes.length < s.objects.length) {
    const m = new THREE.Mesh(objectGeometry, new THREE.MeshStandardMaterial({ color: 0xff0000 }));
    objectMeshes.push(m);
    scene.add(m);
  }
  objectMeshes.forEach((m, k) => {
    m.visible = k < s.objects.length;
    if (!m.visible) return;
    const [x, y, z] = s.objects[k];
    m.position.set(x, y, z);
    const p = s.p[k] || 0;
    m.material.color.setRGB(1 - p, 0.25 + 0.75 * p, 0.2);  // red: unlikely, green: likely
  });
  const place = (ring, k, lift) => {
    ring.visible = k >= 0 && k < s.objects.length;
    if (ring.visible) ring.position.set(s.objects[k][0], s.objects[k][1], s.objects[k][2] + lift);
  };
  place(goalRing, s.goal, 0.055);
  place(promptRing, s.prompted, 0.005);
  while (links.length < s.links.length) {
    const m = new THREE.Mesh(new THREE.CylinderGeometry(1, 1, 1, 16), linkMaterial);
    links.push(m);
    scene.add(m);
  }
  s.links.forEach((l, i) => setCapsule(links[i], l.slice(0, 3), l.slice(3, 6), l[6]));
  links.forEach((m) => { m.visible = !s.replay; });  // a replayed trial has no joints: the EE only
  ee.position.set(...s.ee);
  pointer.position.set(...input.target);
  pointer.visible = input.clutch;
  pointerLine.visible = input.clutch;
  pointerLine.geometry.setFromPoints([new THREE.Vector3(...s.ee), new THREE.Vector3(...input.target)]);
  pointerLine.computeLineDistances();
  const f = new THREE.Vector3(...s.force);
  arrow.visible = s.guidance && s.clutch && f.length() > 1e-3;
  if (arrow.visible) {
    arrow.position.set(...s.ee);
    arrow.setDirection(f.clone().normalize());
    arrow.setLength(Math.max(0.04, 0.02 * f.length()), 0.03, 0.02);  // 2 cm per newton
  }
  ig.arrowDir = arrow.visible ? [f.x, f.y, f.z] : null;
  // panel
  $('goal').textContent = s.goal >= 0 ? `object ${s.goal}` : '–';
  $('probs').textContent = s.p.map((p, k) => `${k}: ${(100 * p).toFixed(0)}%`).join('  ');
  $('force').textContent = `${s.force_n.toFixed(2)} N${s.guidance ? '' : ' (guidance off)'}`;
  $('clutch').textContent = (s.clutch ? 'pressed' : 'released (robot frozen)') +
      (s.input_timeouts ? `; ${s.input_timeouts} released for want of input` : '');
  $('fault').textContent = s.fault;
  $('loop').textContent = `${s.loop.rate_hz.toFixed(0)} Hz, late ≤ ${s.loop.late_max_us.toFixed(0)} µs, ${s.loop.overruns} overruns`;
  $('recorded').textContent = `${s.recorded} trials`;
  if (s.replay) $('task').textContent = `Replay: ${s.t.toFixed(1)} / ${s.replay_duration.toFixed(1)} s, the trial's goal is object ${s.prompted}.`;
  else $('ttc').textContent = s.prompted < 0 ? 'Hold Space to start.' :
      s.contact_time >= 0 ? `Contact after ${s.contact_time.toFixed(2)} s.` : s.clutch ? `${s.trial_time.toFixed(1)} s…` : '';
  const r = ig.rtts.slice(-200).sort((a, b) => a - b);
  if (r.length) $('rtt').textContent = `median ${r[r.length >> 1].toFixed(1)} ms, p99 ${r[Math.floor(r.length * 0.99)].toFixed(1)} ms`;
  drawPlot();
}
function drawPlot() {
  const c = $('plot'), g = c.getContext('2d');
  g.clearRect(0, 0, c.width, c.height);
  if (history.length < 2) return;
  const t1 = history[history.length - 1][0], t0 = t1 - 5;
  const n = history[history.length - 1].length - 1;
  for (let k = 0; k < n; k++) {
    g.strokeStyle = palette[k % palette.length];
    g.lineWidth = ig.state && k === ig.state.prompted ? 3 : 1.5;
    g.beginPath();
    history.forEach((h, i) => {
      const x = ((h[0] - t0) / 5) * c.width, y = c.height - (h[k + 1] || 0) * (c.height - 4) - 2;
      i ? g.lineTo(x, y) : g.moveTo(x, y);
    });
    g.stroke();
  }
}

let lastFrame = performance.now();
function frame(now) {
  const dt = Math.min(0.1, (now - lastFrame) / 1000);
  lastFrame = now;
  pollKeysAndGamepad(dt);
  render();
  renderer.render(scene, camera);
  requestAnimationFrame(frame);
}
setInterval(sendInput, 10);  // 100 Hz, whether or not frames are drawn
connect();
requestAnimationFrame(frame);
