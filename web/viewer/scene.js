// SPDX-License-Identifier: BSD-3-Clause
// The 3D view (three.js): the estimated trajectory, the ground truth, the window's landmarks and
// the camera frusta at the current pose, in VkVIO's world frame (z up, against gravity).

const COLORS = { trajectory: 0xff8800, groundTruth: 0x8c9bab, landmarks: 0x33ccff, frusta: 0xf4e04d };

class GrowingLine {
  constructor(THREE, color) {
    this.THREE = THREE;
    this.count = 0;
    this.array = new Float32Array(3 * 1024);
    this.geometry = new THREE.BufferGeometry();
    this.geometry.setAttribute('position', new THREE.BufferAttribute(this.array, 3));
    this.line = new THREE.Line(this.geometry, new THREE.LineBasicMaterial({ color }));
    this.line.frustumCulled = false;
    // WebGL draws lines 1 px wide whatever linewidth says: a dot per pose makes the path readable.
    this.dots = new THREE.Points(this.geometry, new THREE.PointsMaterial({ color, size: 6, sizeAttenuation: false }));
    this.dots.frustumCulled = false;
  }
  set(points) {  // [[x, y, z], ...]
    this.count = 0;
    for (const p of points) this.push(p);
  }
  push(p) {
    if (3 * (this.count + 1) > this.array.length) {
      const bigger = new Float32Array(this.array.length * 2);
      bigger.set(this.array);
      this.array = bigger;
      this.geometry.setAttribute('position', new this.THREE.BufferAttribute(this.array, 3));
    }
    this.array.set(p, 3 * this.count++);
    this.geometry.attributes.position.needsUpdate = true;
    this.geometry.setDrawRange(0, this.count);
  }
}

export class Scene {
  constructor(THREE, OrbitControls, container) {
    this.THREE = THREE;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio);
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0x101418);
    this.camera = new THREE.PerspectiveCamera(50, 1, 0.01, 1e4);
    this.camera.up.set(0, 0, 1);
    this.camera.position.set(-4, -4, 4);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.userMoved = false;
    this.controls.addEventListener('start', () => { this.userMoved = true; });
    // 1 m cells in the x-y plane (z is up). No AxesHelper: its orange would pass for the trajectory.
    const grid = new THREE.GridHelper(40, 40, 0x3a4450, 0x262d36);
    grid.rotation.x = Math.PI / 2;
    this.scene.add(grid);
    this.trajectory = new GrowingLine(THREE, COLORS.trajectory);
    this.groundTruth = new GrowingLine(THREE, COLORS.groundTruth);
    this.scene.add(this.groundTruth.line, this.trajectory.line, this.trajectory.dots);
    this.landmarks = new THREE.Points(new THREE.BufferGeometry(),
      new THREE.PointsMaterial({ color: COLORS.landmarks, size: 3, sizeAttenuation: false }));
    this.landmarks.frustumCulled = false;
    this.frusta = new THREE.LineSegments(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: COLORS.frusta }));
    this.frusta.frustumCulled = false;
    this.scene.add(this.landmarks, this.frusta);
    this.T_imu_cams = [];
    this.bounds = new THREE.Box3();
    this.container = container;
  }

  setTrajectory(points) { this.trajectory.set(points); points.forEach((p) => this.grow(p)); }
  addPose(p) { this.trajectory.push(p); this.grow(p); }
  setGroundTruth(points) { this.groundTruth.set(points); }
  setLandmarks(xyz) {
    this.landmarks.geometry.setAttribute('position', new this.THREE.BufferAttribute(xyz, 3));
  }
  setCameras(transforms) {  // imu -> camK, from /tf_static
    const THREE = this.THREE;
    this.T_imu_cams = transforms.map((t) => new THREE.Matrix4().compose(
      new THREE.Vector3(...t.p), new THREE.Quaternion(...t.q), new THREE.Vector3(1, 1, 1)));
  }
  setBody(p, q) {  // T_world_imu: the frusta of every camera there
    const THREE = this.THREE;
    const T_world_imu = new THREE.Matrix4().compose(new THREE.Vector3(...p), new THREE.Quaternion(...q),
      new THREE.Vector3(1, 1, 1));
    const size = Math.max(0.01, this.bounds.getSize(new THREE.Vector3()).length() * 0.04);
    const corners = [[-1, -0.75], [1, -0.75], [1, 0.75], [-1, 0.75]].map(
      ([x, y]) => new THREE.Vector3(x * size, y * size, 1.2 * size));
    const points = [];
    for (const T_imu_cam of this.T_imu_cams) {
      const T = T_world_imu.clone().multiply(T_imu_cam);
      const c = new THREE.Vector3().applyMatrix4(T);
      const w = corners.map((k) => k.clone().applyMatrix4(T));
      for (let i = 0; i < 4; ++i) points.push(c, w[i], w[i], w[(i + 1) % 4]);
      this.bounds.expandByPoint(c);  // the cameras stay in view too
    }
    this.frusta.geometry.setFromPoints(points);
  }
  grow(p) { this.bounds.expandByPoint(new this.THREE.Vector3(...p)); }

  render() {
    const w = this.container.clientWidth, h = this.container.clientHeight;
    const canvas = this.renderer.domElement;
    if (canvas.width !== Math.floor(w * window.devicePixelRatio) || canvas.height !== Math.floor(h * window.devicePixelRatio)) {
      this.renderer.setSize(w, h, false);
      this.camera.aspect = w / Math.max(1, h);
      this.camera.updateProjectionMatrix();
    }
    if (!this.userMoved && !this.bounds.isEmpty()) {  // keep the whole trajectory in view
      const THREE = this.THREE;
      const center = this.bounds.getCenter(new THREE.Vector3());
      const radius = Math.max(0.05, this.bounds.getSize(new THREE.Vector3()).length() / 2);
      this.controls.target.copy(center);
      this.camera.position.copy(center).add(new THREE.Vector3(-0.6, -1.2, 1.0).multiplyScalar(radius * 1.6));
    }
    this.controls.update();
    this.renderer.render(this.scene, this.camera);
  }
}
