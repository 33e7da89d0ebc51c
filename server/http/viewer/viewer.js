// quadgrasp's viewer: a worked client of the public API (index.html says what it is).
// Frames as the API gives them: the object frame O, metres, z up; triads red/green/blue
// = x/y/z (meshcat, Drake). A grasp frame G: x_G closes the fingers, z_G is the approach.
'use strict';

const app = document.getElementById('app');
const $ = (id) => document.getElementById(id);

// ---- state on the root element, for people and browser drivers alike ----------------
function setState(status, error) {
  app.dataset.status = status;
  app.dataset.error = error || '';
  $('message').textContent = error || '';
}

// ---- the API ----------------------------------------------------------------------------
// With --api-key-file the server let this page open only with the key in its cookie
// (GET /viewer/login sets it); /v1 wants it as a bearer token. Asked for again on a 401.
function apiKey() {
  const cookie = document.cookie.split('; ').find((c) => c.startsWith('quadgrasp_api_key='));
  return cookie ? decodeURIComponent(cookie.slice('quadgrasp_api_key='.length)) : null;
}
function keepKey(key) {  // as the key page does
  document.cookie = 'quadgrasp_api_key=' + encodeURIComponent(key) + '; path=/; SameSite=Strict';
}
async function call(path, body, contentType) {
  for (let attempt = 0; attempt < 2; ++attempt) {
    const headers = { 'Content-Type': contentType || 'application/json' };
    if (apiKey()) headers.Authorization = 'Bearer ' + apiKey();
    const res = await fetch(path, {
      method: 'POST', headers,
      body: contentType ? body : JSON.stringify(body),
    });
    if (res.status === 401 && attempt === 0) {
      const key = window.prompt('This service needs its API key:');
      if (!key) throw new Error('401: the service needs an API key');
      keepKey(key.trim());
      continue;
    }
    const answer = await res.json();
    if (!res.ok) throw new Error(res.status + ': ' + (answer.detail || answer.title));
    return answer;
  }
  throw new Error('the API key was not accepted');
}

// ---- the scene ---------------------------------------------------------------------------
const sceneDiv = $('scene');
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio || 1);
sceneDiv.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xf4f4f4);
const camera = new THREE.PerspectiveCamera(40, 1, 0.001, 100);
camera.up.set(0, 0, 1);
camera.position.set(0.3, -0.3, 0.25);
const controls = new THREE.OrbitControls(camera, renderer.domElement);
scene.add(new THREE.HemisphereLight(0xffffff, 0x666666, 0.9));
const sun = new THREE.DirectionalLight(0xffffff, 0.6);
sun.position.set(1, -1, 2);
scene.add(sun);
scene.add(new THREE.AxesHelper(0.05));  // the object frame O

function resize() {
  const w = sceneDiv.clientWidth, h = sceneDiv.clientHeight;
  renderer.setSize(w, h);
  camera.aspect = w / Math.max(1, h);
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', resize);
resize();
(function loop() {
  controls.update();
  renderer.render(scene, camera);
  requestAnimationFrame(loop);
})();

let meshObject = null;   // the object's triangles, one colour per face
let graspGroup = null;   // every drawn grasp
let obstacleGroup = null;
let seg = null;          // the segment answer
let planned = null;      // the plan answer
let geometry = null;     // {positions: Float32Array (absolute, m), triangles: Uint32Array}
let faceCluster = null;  // face -> cluster index at the shown level
let selected = -1;

function decodeWords(text, Type) {
  const bytes = Uint8Array.from(atob(text), (c) => c.charCodeAt(0));
  const view = new DataView(bytes.buffer);
  const out = new Type(bytes.length / 4);
  for (let i = 0; i < out.length; ++i)
    out[i] = Type === Float32Array ? view.getFloat32(4 * i, true) : view.getUint32(4 * i, true);
  return out;
}

// ---- clusters ----------------------------------------------------------------------------
const typeHue = {
  ellipsoid: 0.0, elliptic_cylinder: 0.58, one_sheet_hyperboloid: 0.33,
  plane: 0.12, two_sheet_hyperboloid: 0.8, elliptic_cone: 0.9,
};
function clusterColour(cluster, k) {
  const hue = typeHue[cluster.type] !== undefined ? typeHue[cluster.type] : 0.7;
  return new THREE.Color().setHSL(hue, 0.55, 0.45 + 0.3 * ((k * 0.618) % 1));
}

function drawMesh() {
  if (meshObject) scene.remove(meshObject);
  const level = seg.levels[Number($('level').value) || 0];
  const tri = geometry.triangles, pos = geometry.positions;
  const faces = tri.length / 3;
  faceCluster = new Int32Array(faces).fill(-1);
  const colourOf = [];
  level.clusters.forEach((c, k) => {
    colourOf.push(clusterColour(c, k));
    for (const f of c.face_ids) faceCluster[f] = k;
  });
  const p = new Float32Array(faces * 9), col = new Float32Array(faces * 9);
  const grey = new THREE.Color(0x999999);
  for (let f = 0; f < faces; ++f) {
    const c = faceCluster[f] >= 0 ? colourOf[faceCluster[f]] : grey;
    for (let k = 0; k < 3; ++k) {
      const v = tri[3 * f + k];
      for (let i = 0; i < 3; ++i) p[9 * f + 3 * k + i] = pos[3 * v + i];
      col[9 * f + 3 * k] = c.r, col[9 * f + 3 * k + 1] = c.g, col[9 * f + 3 * k + 2] = c.b;
    }
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(p, 3));
  g.setAttribute('color', new THREE.BufferAttribute(col, 3));
  g.computeVertexNormals();
  meshObject = new THREE.Mesh(g, new THREE.MeshLambertMaterial({
    vertexColors: THREE.VertexColors, side: THREE.DoubleSide,
    transparent: true, opacity: 0.95 }));
  scene.add(meshObject);
  // The legend by quadric type.
  const byType = {};
  level.clusters.forEach((c) => { byType[c.type] = (byType[c.type] || 0) + 1; });
  $('legend').innerHTML = Object.keys(byType).sort().map((t) =>
    '<div><span class="swatch" style="background:' +
    new THREE.Color().setHSL(typeHue[t] !== undefined ? typeHue[t] : 0.7, 0.55, 0.55).getStyle() +
    '"></span>' + t + ': ' + byType[t] + '</div>').join('');
  app.dataset.clusters = String(level.clusters.length);
}

function frameTheMesh() {
  const box = new THREE.Box3().setFromObject(meshObject);
  const centre = box.getCenter(new THREE.Vector3());
  const size = box.getSize(new THREE.Vector3()).length();
  controls.target.copy(centre);
  camera.position.copy(centre).add(new THREE.Vector3(1.1, -1.1, 0.8).multiplyScalar(size));
  camera.near = size / 100, camera.far = size * 100;
  camera.updateProjectionMatrix();
}

// ---- grasps ------------------------------------------------------------------------------
function poseMatrix(pose) {
  const m = new THREE.Matrix4();
  const q = pose.orientation;
  m.compose(new THREE.Vector3(...pose.position), new THREE.Quaternion(q[0], q[1], q[2], q[3]),
            new THREE.Vector3(1, 1, 1));
  return m;
}

function box(x0, x1, y0, y1, z0, z1, colour, opacity) {
  const m = new THREE.Mesh(
    new THREE.BoxBufferGeometry(x1 - x0, y1 - y0, z1 - z0),
    // Transparent boxes write no depth: what lies behind them (a pressure field on the
    // object) still shows through.
    new THREE.MeshLambertMaterial({ color: colour, transparent: opacity < 1, opacity,
                                    depthWrite: opacity >= 1 }));
  m.position.set((x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2);
  return m;
}

// The gripper's boxes (DESIGN §3) in G for a grasp of width W.
// Faint when another grasp is selected; the selected one half transparent, so that its
// pressure fields show through the fingers.
function gripperObject(grasp, gripper, highlighted, faint) {
  const g = new THREE.Group();
  const W = grasp.width, t = gripper.finger_thickness, w = gripper.pad_width;
  const l = gripper.pad_length, L = gripper.finger_length, palm = gripper.palm_size;
  const colour = highlighted ? 0xff8800 : 0x5577aa;
  const opacity = highlighted ? 0.45 : faint ? 0.1 : 0.35;
  const zRoot = l / 2 - L;
  for (const k of [1, -1]) {
    const xa = k * W / 2, xb = k * (W / 2 + t);
    g.add(box(Math.min(xa, xb), Math.max(xa, xb), -w / 2, w / 2, zRoot, l / 2, colour, opacity));
    // the pad: the fingertip's inner face
    const pad = box(Math.min(xa, xa + k * 0.0008), Math.max(xa, xa + k * 0.0008), -w / 2, w / 2,
                    -l / 2, l / 2, highlighted ? 0x222222 : 0x334455, opacity);
    g.add(pad);
  }
  g.add(box(-palm[0] / 2, palm[0] / 2, -palm[1] / 2, palm[1] / 2, zRoot - palm[2], zRoot,
            colour, opacity));
  const triad = new THREE.AxesHelper(Math.max(0.02, l / 2));  // the TCP
  g.add(triad);
  if (highlighted) {  // the approach path: pregrasp_distance back along −z_G
    const d = gripper.pregrasp_distance;
    const path = new THREE.BufferGeometry().setFromPoints(
      [new THREE.Vector3(0, 0, -d), new THREE.Vector3(0, 0, 0)]);
    g.add(new THREE.Line(path, new THREE.LineDashedMaterial(
      { color: 0xcc0000, dashSize: d / 10, gapSize: d / 20 })).computeLineDistances());
  }
  g.matrixAutoUpdate = false;
  g.matrix.copy(poseMatrix(grasp.pose));
  return g;
}

// A pad's pressure field as a heat map of its cells, in the object frame.
function pressureObject(p) {
  const n = p.ny * p.nz;
  let top = 0;
  for (const v of p.values) top = Math.max(top, v);
  const pos = new Float32Array(n * 18), col = new Float32Array(n * 18);
  const o = new THREE.Vector3(...p.origin), ey = new THREE.Vector3(...p.y_axis);
  const ez = new THREE.Vector3(...p.z_axis), ex = new THREE.Vector3(...p.x_axis);
  const lift = ex.clone().multiplyScalar(-0.0003);  // just off the surface, on the pad's side
  let k = 0;
  for (let iz = 0; iz < p.nz; ++iz)
    for (let iy = 0; iy < p.ny; ++iy) {
      const v = p.values[iz * p.ny + iy];
      if (!(v > 0)) continue;
      const c = new THREE.Color().setHSL(0.66 * (1 - v / top), 1, 0.5);  // blue → red
      const y0 = p.y0 + iy * p.dy, z0 = p.z0 + iz * p.dz;
      const corner = (y, z) => o.clone().add(lift).addScaledVector(ey, y).addScaledVector(ez, z);
      const quad = [corner(y0, z0), corner(y0 + p.dy, z0), corner(y0 + p.dy, z0 + p.dz),
                    corner(y0, z0), corner(y0 + p.dy, z0 + p.dz), corner(y0, z0 + p.dz)];
      for (const q of quad) {
        pos[3 * k] = q.x, pos[3 * k + 1] = q.y, pos[3 * k + 2] = q.z;
        col[3 * k] = c.r, col[3 * k + 1] = c.g, col[3 * k + 2] = c.b;
        ++k;
      }
    }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(pos.subarray(0, 3 * k), 3));
  g.setAttribute('color', new THREE.BufferAttribute(col.subarray(0, 3 * k), 3));
  const heat = new THREE.Mesh(g, new THREE.MeshBasicMaterial(
    { vertexColors: THREE.VertexColors, side: THREE.DoubleSide, transparent: true,
      opacity: 1 }));
  heat.renderOrder = 10;  // after the fingers; the object hides the far pad's field
  return heat;
}

function mm(v) { return v === undefined || v === null ? '–' : (1000 * v).toFixed(2); }
function num(v, d) { return v === undefined || v === null ? '–' : Number(v).toFixed(d); }

function drawGrasps() {
  if (graspGroup) scene.remove(graspGroup);
  graspGroup = new THREE.Group();
  const gripper = planned.gripper;
  planned.grasps.forEach((g, i) => {
    graspGroup.add(gripperObject(g, gripper, i === selected, selected >= 0 && i !== selected));
    if (i === selected)
      for (const c of g.contacts) if (c.pressure) graspGroup.add(pressureObject(c.pressure));
  });
  scene.add(graspGroup);
  app.dataset.grasps = String(planned.grasps.length);
  app.dataset.selected = selected >= 0 ? String(selected) : '';
}

function listGrasps() {
  const rows = planned.grasps.map((g, i) =>
    '<tr class="grasp' + (i === selected ? ' selected' : '') + '" data-index="' + i + '">' +
    '<td>' + g.rank + '</td><td>' + mm(g.stability_index) + '</td><td>' +
    mm(g.contacts[0].e_n) + ' / ' + mm(g.contacts[1].e_n) + '</td><td>' +
    g.contacts[0].condition + '/' + g.contacts[1].condition + '</td><td>' + mm(g.width) +
    '</td><td>' + num(g.epsilon, 3) + '</td><td>' + mm(g.robust_index) + '</td><td>' +
    num(g.required_grip_force, 1) + '</td></tr>');
  const body = $('grasps').querySelector('tbody');
  body.innerHTML = rows.join('');
  for (const tr of body.querySelectorAll('tr.grasp'))
    tr.addEventListener('click', () => select(Number(tr.dataset.index)));
}

function showDetails(g, rejected) {
  if (rejected) {
    $('details').textContent = 'rejected: ' + rejected;
    return;
  }
  const c = g.contacts;
  $('details').textContent =
    'grasp ' + g.rank + (g.source ? ' on ' + g.source.type + ' (level ' + g.source.level +
    ', clusters ' + g.source.clusters.join(', ') + ')' : '') + '\n' +
    'stability index ' + mm(g.stability_index) + ' mm, epsilon ' + num(g.epsilon, 4) + '\n' +
    'width ' + mm(g.width) + ' mm' + '\n' +
    c.map((p, i) => 'pad ' + (i ? '−x' : '+x') + ': ' + p.condition + ', ' + p.regions +
      ' patch(es), ' + p.stress_model + ', e_n ' + mm(p.e_n) + ' mm, area ' +
      num(1e6 * p.area, 1) + ' mm²').join('\n') +
    (g.robust_index !== undefined ? '\nrobust index ' + mm(g.robust_index) + ' mm' : '') +
    (g.required_grip_force !== undefined ? '\nrequired grip force ' +
      num(g.required_grip_force, 2) + ' N' : '');
}

// The camera on the selected grasp's first pad: its contact in the middle, seen through
// the finger (from outside it, against the closing direction) and a little from the
// side, a few pad lengths away: the pressure field face on.
function lookAtSelected() {
  if (selected < 0) return;
  const g = planned.grasps[selected];
  const X = poseMatrix(g.pose);
  const target = g.contacts[0].pressure ? new THREE.Vector3(...g.contacts[0].pressure.origin)
                                        : new THREE.Vector3().setFromMatrixPosition(X);
  const closing = new THREE.Vector3().setFromMatrixColumn(X, 0);  // pad 0 closes along −x_G
  const side = new THREE.Vector3().setFromMatrixColumn(X, 1);
  const d = 3 * planned.gripper.pad_length;
  controls.target.copy(target);
  camera.position.copy(target).addScaledVector(closing, d).addScaledVector(side, d / 4);
  camera.near = d / 100, camera.far = d * 100;
  camera.updateProjectionMatrix();
}

function select(i) {
  selected = i;
  $('slide').value = 0, $('turn').value = 0;
  $('slide_mm').textContent = '0', $('turn_deg').textContent = '0';
  edited = null;
  drawGrasps();
  listGrasps();
  showDetails(planned.grasps[i]);
}

// ---- editing: slide along the approach, turn about it, scored again live ----------------
let edited = null, scoring = null;
async function rescore() {
  if (selected < 0) return;
  const base = planned.grasps[selected];
  const d = Number($('slide').value) / 1000, a = Number($('turn').value) * Math.PI / 180;
  $('slide_mm').textContent = $('slide').value, $('turn_deg').textContent = $('turn').value;
  const X = poseMatrix(base.pose)
    .multiply(new THREE.Matrix4().makeTranslation(0, 0, d))
    .multiply(new THREE.Matrix4().makeRotationZ(a));
  const p = new THREE.Vector3(), q = new THREE.Quaternion(), s = new THREE.Vector3();
  X.decompose(p, q, s);
  const request = {
    mesh_id: seg.mesh_id, gripper: planned.gripper, obstacles: obstacles(),
    grasp: { pose: { position: [p.x, p.y, p.z], orientation: [q.x, q.y, q.z, q.w] } },
    include: ['pressure'],
  };
  if (base.source) request.grasp.source = base.source;
  const mine = scoring = call('/v1/score', request);
  try {
    const answer = await mine;
    if (mine !== scoring) return;  // a later move asked again
    const g = answer.grasp;
    g.rank = base.rank;
    if (graspGroup) scene.remove(graspGroup);
    graspGroup = new THREE.Group();
    if (!answer.rejected) {
      graspGroup.add(gripperObject(g, planned.gripper, true));
      for (const c of g.contacts) if (c.pressure) graspGroup.add(pressureObject(c.pressure));
    } else {
      graspGroup.add(gripperObject({ pose: g.pose, width: base.width }, planned.gripper, true));
    }
    scene.add(graspGroup);
    showDetails(g, answer.rejected);
    $('details').dataset.edit = 'slid ' + $('slide').value + ' turned ' + $('turn').value;
  } catch (e) {
    setState('error', e.message);
  }
}
$('slide').addEventListener('input', rescore);
$('look').addEventListener('click', lookAtSelected);
$('turn').addEventListener('input', rescore);

// ---- obstacles -----------------------------------------------------------------------
function obstacles() {
  let list = [];
  try { list = JSON.parse($('obstacles').value || '[]'); } catch (e) {
    throw new Error('obstacles: ' + e.message);
  }
  if ($('table').checked && seg)
    list.push({ type: 'plane', point: [0, 0, seg.mesh.bbox_min[2]], normal: [0, 0, 1] });
  return list;
}

function drawObstacles(list) {
  if (obstacleGroup) scene.remove(obstacleGroup);
  obstacleGroup = new THREE.Group();
  const size = new THREE.Vector3(...seg.mesh.bbox_max).sub(new THREE.Vector3(...seg.mesh.bbox_min))
    .length();
  for (const o of list) {
    if (o.type === 'plane') {
      const plane = new THREE.Mesh(new THREE.PlaneBufferGeometry(3 * size, 3 * size),
        new THREE.MeshLambertMaterial({ color: 0x8b6d4f, transparent: true, opacity: 0.35,
                                        side: THREE.DoubleSide }));
      plane.position.set(...o.point);
      plane.lookAt(new THREE.Vector3(...o.point).add(new THREE.Vector3(...o.normal)));
      obstacleGroup.add(plane);
    } else if (o.type === 'box') {
      const b = box(-o.size[0] / 2, o.size[0] / 2, -o.size[1] / 2, o.size[1] / 2,
                    -o.size[2] / 2, o.size[2] / 2, 0x888888, 0.4);
      const g = new THREE.Group();
      g.add(b);
      g.matrixAutoUpdate = false;
      g.matrix.copy(poseMatrix({ position: o.pose.position,
                                 orientation: o.pose.orientation || [0, 0, 0, 1] }));
      obstacleGroup.add(g);
    } else if (o.type === 'mesh') {  // by id (its geometry asked for) or inline arrays
      const group = obstacleGroup;
      const drawn = (vertices, faces) => {
        const g = new THREE.BufferGeometry();
        g.setAttribute('position', new THREE.BufferAttribute(Float32Array.from(vertices.flat()), 3));
        g.setIndex(faces.flat());
        g.computeVertexNormals();
        const m = new THREE.Mesh(g, new THREE.MeshLambertMaterial(
          { color: 0x777777, transparent: true, opacity: 0.5, depthWrite: false }));
        if (o.pose) {
          m.matrixAutoUpdate = false;
          m.matrix.copy(poseMatrix({ position: o.pose.position,
                                     orientation: o.pose.orientation || [0, 0, 0, 1] }));
        }
        group.add(m);
      };
      if (o.mesh && o.mesh.vertices) {
        drawn(o.mesh.vertices, o.mesh.faces);
      } else if (o.mesh_id) {
        call('/v1/segment', { mesh_id: o.mesh_id, include: ['geometry'], levels: [0.008] })
          .then((a) => {
            const geo = a.mesh.geometry, off = decodeWords(geo.positions, Float32Array);
            const t = decodeWords(geo.triangles, Uint32Array), v = [], f = [];
            for (let i = 0; i < off.length; i += 3)
              v.push([off[i] + geo.origin[0], off[i + 1] + geo.origin[1], off[i + 2] + geo.origin[2]]);
            for (let i = 0; i < t.length; i += 3) f.push([t[i], t[i + 1], t[i + 2]]);
            drawn(v, f);
          })
          .catch((e) => setState('error', 'obstacle ' + o.mesh_id + ': ' + e.message));
      }
    }
  }
  scene.add(obstacleGroup);
  app.dataset.obstacles = String(list.length);
}

// ---- the flow: segment (with geometry) → plan (with pressure) --------------------------
async function plan() {
  setState('loading');
  let gripper;
  try { gripper = JSON.parse($('gripper').value || '{}'); } catch (e) {
    throw new Error('gripper: ' + e.message);
  }
  const list = obstacles();
  planned = await call('/v1/plan', {
    mesh_id: seg.mesh_id, gripper, obstacles: list, include: ['pressure'],
    max_grasps: Number($('max_grasps').value) || 10,
  });
  drawObstacles(list);
  selected = -1;
  drawGrasps();
  listGrasps();
  $('details').textContent = planned.grasps.length ? 'click a grasp' :
    'no grasp: ' + (planned.warnings || []).join(' ');
  setState('ready');
}

async function show(answer) {
  seg = answer;
  const g = seg.mesh.geometry;
  const offsets = decodeWords(g.positions, Float32Array);
  const positions = new Float32Array(offsets.length);
  for (let i = 0; i < offsets.length; ++i) positions[i] = offsets[i] + g.origin[i % 3];
  geometry = { positions, triangles: decodeWords(g.triangles, Uint32Array) };
  $('level').innerHTML = seg.levels.map((l, i) =>
    '<option value="' + i + '">' + (1000 * l.max_error).toFixed(1) + ' mm</option>').join('');
  $('meshinfo').textContent = seg.mesh.faces + ' faces, sent in ' + seg.mesh.unit + '; id ' +
    seg.mesh_id.slice(0, 12) + '…';
  drawMesh();
  frameTheMesh();
  history.replaceState(null, '', '/viewer?mesh_id=' + seg.mesh_id);
  await plan();
}

async function run(step) {
  try {
    await step();
  } catch (e) {
    setState('error', e.message);
  }
}

async function openFile(file) {
  setState('loading');
  const format = file.name.split('.').pop().toLowerCase();
  const query = '?include=geometry&face_ids=true&format=' + encodeURIComponent(format) +
    '&unit=' + $('unit').value;
  await show(await call('/v1/segment' + query, await file.arrayBuffer(),
                        'application/octet-stream'));
}

$('file').addEventListener('change', () => {
  if ($('file').files.length) run(() => openFile($('file').files[0]));
});
$('level').addEventListener('change', () => { if (seg) drawMesh(); });
$('replan').addEventListener('click', () => { if (seg) run(plan); });
$('table').addEventListener('change', () => { if (seg) run(plan); });
sceneDiv.addEventListener('dragover', (e) => { e.preventDefault(); $('drop').style.display = 'flex'; });
sceneDiv.addEventListener('dragleave', () => { $('drop').style.display = 'none'; });
sceneDiv.addEventListener('drop', (e) => {
  e.preventDefault();
  $('drop').style.display = 'none';
  if (e.dataTransfer.files.length) run(() => openFile(e.dataTransfer.files[0]));
});

// Hover: a cluster's type, radii and rms error.
const raycaster = new THREE.Raycaster();
renderer.domElement.addEventListener('mousemove', (e) => {
  const tip = $('tip');
  if (!meshObject) return;
  const r = renderer.domElement.getBoundingClientRect();
  raycaster.setFromCamera(new THREE.Vector2(((e.clientX - r.left) / r.width) * 2 - 1,
                                            -((e.clientY - r.top) / r.height) * 2 + 1), camera);
  const hit = raycaster.intersectObject(meshObject)[0];
  const k = hit ? faceCluster[hit.faceIndex] : -1;
  if (k < 0) { tip.style.display = 'none'; return; }
  const c = seg.levels[Number($('level').value) || 0].clusters[k];
  tip.textContent = 'cluster ' + c.id + ': ' + c.type + ', radii ' +
    c.radii.map((x) => (x === null ? '–' : (1000 * x).toFixed(1))).join(' / ') +
    ' mm, rms ' + (1000 * c.rms_error).toFixed(3) + ' mm, ' + c.face_count + ' faces';
  tip.style.left = (e.clientX - r.left + 12) + 'px';
  tip.style.top = (e.clientY - r.top + 12) + 'px';
  tip.style.display = 'block';
});

// Start: ?mesh_id= opens a mesh the service holds; otherwise wait for a file.
const params = new URLSearchParams(location.search);
if (params.get('table') === '1') $('table').checked = true;
if (params.get('max_grasps')) $('max_grasps').value = params.get('max_grasps');
if (params.get('mesh_id')) {
  run(async () => show(await call('/v1/segment', {
    mesh_id: params.get('mesh_id'), face_ids: true, include: ['geometry'] })));
} else {
  setState('ready');
}
