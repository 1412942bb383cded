// SPDX-License-Identifier: BSD-3-Clause
// ROS 2 CDR (little-endian, after the 4-byte encapsulation header; every primitive aligned to its
// size from there) for the messages VkVIO sends (src/vkvio/viewer/ros2_run_messages.cpp).

export class CdrReader {
  constructor(bytes) {
    this.view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    this.bytes = bytes;
    if (bytes.byteLength < 4 || bytes[1] !== 0x01) throw new Error('not little-endian CDR (encapsulation ' + bytes[1] + ')');
    this.pos = 4;
  }
  align(n) { this.pos += (n - ((this.pos - 4) % n)) % n; }
  u8() { return this.view.getUint8(this.pos++); }
  u32() { this.align(4); const v = this.view.getUint32(this.pos, true); this.pos += 4; return v; }
  i32() { this.align(4); const v = this.view.getInt32(this.pos, true); this.pos += 4; return v; }
  f64() { this.align(8); const v = this.view.getFloat64(this.pos, true); this.pos += 8; return v; }
  str() {
    const n = this.u32();
    const s = new TextDecoder().decode(this.bytes.subarray(this.pos, this.pos + Math.max(0, n - 1)));
    this.pos += n;
    return s;
  }
  octets() { const n = this.u32(); const b = this.bytes.subarray(this.pos, this.pos + n); this.pos += n; return b; }
  header() { const sec = this.i32(); const nsec = this.u32(); return { t: sec + nsec * 1e-9, frame: this.str() }; }
  pose() {
    return { p: [this.f64(), this.f64(), this.f64()], q: [this.f64(), this.f64(), this.f64(), this.f64()] };
  }
}

export function decodeOdometry(bytes) {
  const r = new CdrReader(bytes);
  const header = r.header();
  const child = r.str();
  const pose = r.pose();
  return { t: header.t, frame: header.frame, child, ...pose };
}

export function decodeTf(bytes) {
  const r = new CdrReader(bytes);
  const n = r.u32();
  const transforms = [];
  for (let i = 0; i < n; ++i) {
    const header = r.header();
    const child = r.str();
    transforms.push({ parent: header.frame, child, ...r.pose() });
  }
  return transforms;
}

export function decodePath(bytes) {
  const r = new CdrReader(bytes);
  r.header();
  const n = r.u32();
  const poses = [];
  for (let i = 0; i < n; ++i) {
    const header = r.header();
    poses.push({ t: header.t, ...r.pose() });
  }
  return poses;
}

/// The x, y, z float32 fields of a PointCloud2, as a flat Float32Array.
export function decodePointCloud(bytes) {
  const r = new CdrReader(bytes);
  r.header();
  const height = r.u32();
  const width = r.u32();
  const nFields = r.u32();
  const offsets = {};
  for (let i = 0; i < nFields; ++i) {
    const name = r.str();
    const offset = r.u32();
    const datatype = r.u8();
    r.u32();  // count
    if (datatype === 7) offsets[name] = offset;  // FLOAT32
  }
  const bigEndian = r.u8() !== 0;
  const pointStep = r.u32();
  r.u32();  // row_step
  const data = r.octets();
  const n = width * height;
  const out = new Float32Array(n * 3);
  if (bigEndian || !('x' in offsets && 'y' in offsets && 'z' in offsets)) return out.subarray(0, 0);
  const view = new DataView(data.buffer, data.byteOffset, data.byteLength);
  for (let i = 0; i < n; ++i) {
    out[3 * i] = view.getFloat32(i * pointStep + offsets.x, true);
    out[3 * i + 1] = view.getFloat32(i * pointStep + offsets.y, true);
    out[3 * i + 2] = view.getFloat32(i * pointStep + offsets.z, true);
  }
  return out;
}

export function decodeCompressedImage(bytes) {
  const r = new CdrReader(bytes);
  const header = r.header();
  const format = r.str();
  return { t: header.t, format, data: r.octets() };
}

export function decodeFloat64(bytes) { return new CdrReader(bytes).f64(); }
