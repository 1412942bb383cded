// SPDX-License-Identifier: BSD-3-Clause
// The page's entry point: connects to the server that served it (the Foxglove WebSocket on the
// same port) at once, decodes the run's ROS 2 messages into `state`, and draws that state every
// animation frame: the 3D view once three.js has loaded, the image and the plot.
import { connectFoxglove } from './foxglove.js';
import { decodeCompressedImage, decodeFloat64, decodeOdometry, decodePath, decodePointCloud, decodeTf } from './cdr.js';
import { TimingPlot } from './plot.js';

// Read by tests/viewer: poses drawn, of them `live` from /vkvio/odometry, images and landmark sets shown.
const stats = { poses: 0, live: 0, images: 0, landmarks: 0 };
window.vkvioViewerStats = stats;
const state = { trajectory: [], lastT: -Infinity, body: null, groundTruth: null, landmarks: null, cameras: null };
const changed = new Set(['trajectory']);
let connection = 'connecting…';
const status = document.getElementById('status');

const plot = new TimingPlot(document.getElementById('timing'),
  [{ name: 'fe', color: '#4fc3f7' }, { name: 'be', color: '#ff7043' }]);
const image = document.getElementById('image');
let shownImageUrl = null;

const handlers = {
  '/vkvio/odometry': (bytes) => {
    const odom = decodeOdometry(bytes);
    if (odom.t <= state.lastT) return;
    state.lastT = odom.t;
    state.trajectory.push(odom.p);
    state.body = odom;
    stats.live += 1;
    changed.add('pose');
  },
  '/vkvio/path': (bytes) => {
    const poses = decodePath(bytes);
    if (poses.length === 0) return;
    // The whole path so far: authoritative, also for a page that connected late.
    const last = poses[poses.length - 1];
    const newer = state.trajectory.length > 0 && state.lastT > last.t ? state.trajectory.slice(poses.length) : [];
    state.trajectory = poses.map((p) => p.p).concat(newer);
    if (last.t >= state.lastT) { state.lastT = last.t; state.body = last; }
    changed.add('trajectory');
  },
  '/vkvio/ground_truth': (bytes) => { state.groundTruth = decodePath(bytes).map((p) => p.p); changed.add('groundTruth'); },
  '/tf_static': (bytes) => { state.cameras = decodeTf(bytes).filter((t) => t.child.startsWith('cam')); changed.add('pose'); },
  '/vkvio/landmarks': (bytes) => { state.landmarks = decodePointCloud(bytes); changed.add('landmarks'); },
  '/vkvio/cam0/tracks/compressed': (bytes) => {
    const msg = decodeCompressedImage(bytes);
    const url = URL.createObjectURL(new Blob([msg.data], { type: 'image/' + msg.format }));
    image.onload = () => { if (shownImageUrl) URL.revokeObjectURL(shownImageUrl); shownImageUrl = url; };
    image.src = url;
    stats.images += 1;
  },
  '/vkvio/timing/frontend_ms': (bytes) => plot.push('fe', decodeFloat64(bytes)),
  '/vkvio/timing/backend_ms': (bytes) => plot.push('be', decodeFloat64(bytes)),
};
connectFoxglove(`ws://${location.host}/`, handlers, (text) => { connection = text; });

let scene = null;
const drawState = () => {
  if (changed.has('trajectory')) scene.setTrajectory(state.trajectory);
  else if (changed.has('pose') && state.trajectory.length > scene.trajectory.count) {
    for (const p of state.trajectory.slice(scene.trajectory.count)) scene.addPose(p);
  }
  if (changed.has('groundTruth') && state.groundTruth) scene.setGroundTruth(state.groundTruth);
  if (changed.has('landmarks')) { scene.setLandmarks(state.landmarks); stats.landmarks += 1; }
  if (state.cameras && changed.has('pose')) scene.setCameras(state.cameras);
  if (state.body) scene.setBody(state.body.p, state.body.q);
  stats.poses = scene.trajectory.count;
  changed.clear();
};
const frame = () => {
  if (scene) { if (changed.size > 0) drawState(); scene.render(); }
  plot.draw();
  status.textContent = `${connection} · ${state.trajectory.length} poses · ${stats.images} images`;
  requestAnimationFrame(frame);
};
requestAnimationFrame(frame);

try {
  const THREE = await import('three');
  const { OrbitControls } = await import('three/addons/controls/OrbitControls.js');
  const { Scene } = await import('./scene.js');
  scene = new Scene(THREE, OrbitControls, document.getElementById('scene'));
  changed.add('trajectory').add('groundTruth').add('pose');
  if (state.landmarks) changed.add('landmarks');
} catch (error) {
  const missing = document.getElementById('missing');
  missing.hidden = false;
  missing.textContent = 'The 3D view needs three.js, which was not found under node_modules/three of the page\'s ' +
    'folder: run `bash scripts/setup` (it runs `npm ci` in web/viewer). The image, the plot and Foxglove Studio ' +
    'work without it. (' + error.message + ')';
  console.warn('three.js missing:', error.message);
}
