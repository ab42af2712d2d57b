// The 3D view of report.html: the estimated skeleton over time, with the ground truth, the thinned
// voxel hulls and the rig's cameras. It reads window.VOXCAP_VIEWER (viewer/data.js, written by
// viewer_page.cpp) and needs three.js r111 with OrbitControls loaded before it. World frame:
// metres, Z up. window.voxcapViewer exposes what is shown, for the report's browser test.
(function () {
  'use strict';
  var data = window.VOXCAP_VIEWER;
  var root = document.getElementById('voxcap-viewer');
  if (!root || !data) return;
  var api = { ready: false, index: 0 };
  window.voxcapViewer = api;

  var JOINT_RADIUS = 0.025;      // metres
  var FRUSTUM_COLOUR = 0x8899aa;
  var ESTIMATE_COLOUR = 0xe8590c;
  var TRUTH_COLOUR = 0x2f9e44;
  var VOXEL_COLOUR = 0x4dabf7;

  function element(tag, attributes, parent) {
    var e = document.createElement(tag);
    Object.keys(attributes || {}).forEach(function (k) { e.setAttribute(k, attributes[k]); });
    if (parent) parent.appendChild(e);
    return e;
  }
  function labelled(parent, text, input) {
    var l = element('label', {}, parent);
    l.appendChild(input);
    l.appendChild(document.createTextNode(' ' + text));
    return input;
  }

  // Controls, under the canvas.
  var view = element('div', { id: 'viewer-canvas' }, root);
  var bar = element('div', { class: 'viewer-controls' }, root);
  var play = element('button', { id: 'viewer-play', type: 'button' }, bar);
  play.textContent = 'Play';
  var slider = element('input', {
    id: 'viewer-frame', type: 'range', min: 0, max: Math.max(0, data.frames.length - 1), value: 0
  }, bar);
  var frameLabel = element('span', { id: 'viewer-frame-label' }, bar);
  var speed = element('select', { id: 'viewer-speed', title: 'playback speed' }, bar);
  [0.25, 0.5, 1, 2, 4].forEach(function (s) {
    var o = element('option', { value: s }, speed);
    o.textContent = s + 'x';
    if (s === 1) o.selected = true;
  });
  var showVoxels = labelled(bar, 'voxels', element('input', { id: 'viewer-voxels', type: 'checkbox' }));
  showVoxels.checked = data.hulls.frames.length > 0;
  showVoxels.disabled = data.hulls.frames.length === 0;
  var showTruth = labelled(bar, 'ground truth', element('input', { id: 'viewer-truth', type: 'checkbox' }));
  showTruth.checked = !!data.truth;
  showTruth.disabled = !data.truth;
  var showCameras = labelled(bar, 'cameras', element('input', { id: 'viewer-cameras', type: 'checkbox' }));
  showCameras.checked = true;
  var strip = element('canvas', { id: 'viewer-error', width: 800, height: 48 }, root);
  var errorLabel = element('div', { id: 'viewer-error-label' }, root);

  var renderer;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    view.textContent = 'The 3D view needs WebGL, which this browser does not give: ' + e.message;
    return;
  }
  var width = Math.max(320, root.clientWidth || 800), height = 480;
  renderer.setSize(width, height);
  view.appendChild(renderer.domElement);
  var scene = new THREE.Scene();
  scene.background = new THREE.Color(0xf4f4f4);

  // Where to look: the middle of the estimated joints, and far enough to see them all.
  var box = new THREE.Box3();
  data.poses.forEach(function (p) {
    if (!p) return;
    for (var j = 0; j < p.length; j += 3)
      if (p[j] !== null) box.expandByPoint(new THREE.Vector3(p[j], p[j + 1], p[j + 2]));
  });
  if (box.isEmpty()) box.setFromCenterAndSize(new THREE.Vector3(0, 0, 1), new THREE.Vector3(2, 2, 2));
  var centre = box.getCenter(new THREE.Vector3());
  var extent = Math.max(2, box.getSize(new THREE.Vector3()).length());
  var camera = new THREE.PerspectiveCamera(45, width / height, 0.05, 200);
  camera.up.set(0, 0, 1);
  camera.position.set(centre.x + 0.9 * extent, centre.y - 1.2 * extent, centre.z + 0.6 * extent);
  var controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.target.copy(centre);
  controls.update();

  var grid = new THREE.GridHelper(10, 20, 0xaaaaaa, 0xdddddd);
  grid.rotation.x = Math.PI / 2;  // GridHelper lies in XZ; the floor is XY
  scene.add(grid);
  scene.add(new THREE.AxesHelper(0.5));

  // The cameras as frusta: centre to the four image corners at a fixed depth.
  var cameras = new THREE.Group();
  data.cameras.forEach(function (c) {
    var v = [];
    c.corners.forEach(function (k, i) {
      var n = c.corners[(i + 1) % 4];
      v.push.apply(v, c.centre.concat(k, k, n));
    });
    var g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(v, 3));
    cameras.add(new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: FRUSTUM_COLOUR })));
  });
  scene.add(cameras);

  function skeleton(colour) {
    var group = new THREE.Group();
    var material = new THREE.MeshBasicMaterial({ color: colour });
    var sphere = new THREE.SphereBufferGeometry(JOINT_RADIUS, 12, 8);
    var joints = data.joint_names.map(function () {
      var m = new THREE.Mesh(sphere, material);
      group.add(m);
      return m;
    });
    var bones = new THREE.BufferGeometry();
    bones.setAttribute('position', new THREE.BufferAttribute(new Float32Array(data.bones.length * 6), 3));
    group.add(new THREE.LineSegments(bones, new THREE.LineBasicMaterial({ color: colour })));
    scene.add(group);
    return {
      group: group,
      joints: joints,
      set: function (p) {
        group.visible = !!p;
        if (!p) return;
        joints.forEach(function (m, j) {
          m.visible = p[3 * j] !== null;
          if (m.visible) m.position.set(p[3 * j], p[3 * j + 1], p[3 * j + 2]);
        });
        var a = bones.attributes.position;
        data.bones.forEach(function (b, i) {
          var ok = p[3 * b[0]] !== null && p[3 * b[1]] !== null;
          for (var e = 0; e < 2; ++e) {
            var j = ok ? b[e] : b[0];
            a.setXYZ(2 * i + e, ok ? p[3 * j] : 0, ok ? p[3 * j + 1] : 0, ok ? p[3 * j + 2] : 0);
          }
        });
        a.needsUpdate = true;
        bones.computeBoundingSphere();
      }
    };
  }
  var estimate = skeleton(ESTIMATE_COLOUR);
  var truth = skeleton(TRUTH_COLOUR);

  // Hulls: base64 of little-endian int16 millimetres, decoded when first shown.
  var decoded = {};
  function hullPoints(h) {
    if (decoded[h]) return decoded[h];
    var bytes = atob(data.hulls.points[h]);
    var view16 = new DataView(new ArrayBuffer(bytes.length));
    for (var i = 0; i < bytes.length; ++i) view16.setUint8(i, bytes.charCodeAt(i));
    var out = new Float32Array(bytes.length / 2);
    for (var k = 0; k < out.length; ++k) out[k] = view16.getInt16(2 * k, true) / 1000;
    decoded[h] = out;
    return out;
  }
  var voxelMaterial = new THREE.PointsMaterial({
    color: VOXEL_COLOUR, size: 0.02, transparent: true, opacity: 0.45, depthWrite: false
  });
  var voxels = new THREE.Points(new THREE.BufferGeometry(), voxelMaterial);
  scene.add(voxels);
  var shownHull = -1;
  // The last hull at or before `frame`, or -1.
  function hullFor(frame) {
    var f = data.hulls.frames, lo = 0, hi = f.length - 1, best = -1;
    while (lo <= hi) {
      var mid = (lo + hi) >> 1;
      if (f[mid] <= frame) { best = mid; lo = mid + 1; } else hi = mid - 1;
    }
    return best;
  }

  function drawStrip() {
    var g = strip.getContext('2d'), w = strip.width, h = strip.height;
    g.clearRect(0, 0, w, h);
    var e = data.error_mm;
    if (!e) {
      // No truth: the strip shows which frames have a pose.
      g.fillStyle = '#4dabf7';
      var w1 = w / Math.max(1, data.frames.length);
      data.poses.forEach(function (p, i) { if (p) g.fillRect(i * w1, 8, Math.ceil(w1), h - 16); });
      g.fillStyle = '#222';
      g.fillRect(api.index * w1, 0, Math.max(1, w1), h);
      return;
    }
    var top = 1;
    e.forEach(function (v) { if (v !== null && v > top) top = v; });
    g.strokeStyle = '#e8590c';
    g.beginPath();
    var n = Math.max(1, e.length - 1), pen = false;
    e.forEach(function (v, i) {
      if (v === null) { pen = false; return; }
      var x = i / n * (w - 1), y = h - 2 - v / top * (h - 4);
      if (pen) g.lineTo(x, y); else g.moveTo(x, y);
      pen = true;
    });
    g.stroke();
    g.fillStyle = '#555';
    g.fillText(top.toFixed(0) + ' mm', 4, 10);
    g.strokeStyle = '#222';
    g.beginPath();
    var cx = api.index / n * (w - 1);
    g.moveTo(cx, 0);
    g.lineTo(cx, h);
    g.stroke();
  }

  function show(index) {
    index = Math.max(0, Math.min(data.frames.length - 1, index | 0));
    api.index = index;
    slider.value = index;
    var frame = data.frames[index];
    estimate.set(data.poses[index]);
    truth.set(data.truth ? data.truth[index] : null);
    truth.group.visible = truth.group.visible && showTruth.checked;
    var h = showVoxels.checked ? hullFor(frame) : -1;
    voxels.visible = h >= 0;
    if (h >= 0 && h !== shownHull) {
      voxels.geometry.setAttribute('position', new THREE.BufferAttribute(hullPoints(h), 3));
      voxels.geometry.computeBoundingSphere();
      voxelMaterial.size = data.hulls.point_size[h];
      shownHull = h;
    }
    cameras.visible = showCameras.checked;
    frameLabel.textContent = ' frame ' + frame + ' (' + (index + 1) + '/' + data.frames.length + ')';
    var e = data.error_mm ? data.error_mm[index] : null;
    errorLabel.textContent = data.error_mm
      ? 'Eq. (7) error at frame ' + frame + ': ' + (e === null ? 'no pose' : e.toFixed(1) + ' mm')
      : 'Frame ' + frame + (data.poses[index] ? ' has a pose' : ' has no pose') +
        ' (the strip: frames with a pose in blue; the dataset has no ground truth).';
    drawStrip();
  }

  var playing = false, position = 0, last = null;
  play.addEventListener('click', function () {
    playing = !playing;
    play.textContent = playing ? 'Pause' : 'Play';
    position = api.index;
    last = null;
  });
  slider.addEventListener('input', function () {
    position = +slider.value;
    show(position);
  });
  [showVoxels, showTruth, showCameras].forEach(function (c) {
    c.addEventListener('change', function () { show(api.index); });
  });
  strip.addEventListener('click', function (ev) {
    var r = strip.getBoundingClientRect();
    position = Math.round((ev.clientX - r.left) / r.width * (data.frames.length - 1));
    show(position);
  });

  function tick(now) {
    if (playing && last !== null) {
      position += (now - last) / 1000 * data.fps * (+speed.value);
      if (position > data.frames.length - 1) position = 0;
      if ((position | 0) !== api.index) show(position);
    }
    last = now;
    controls.update();
    renderer.render(scene, camera);
    requestAnimationFrame(tick);
  }

  // What the page shows, for tests: the frame number and each estimated joint's position.
  api.frame = function () { return data.frames[api.index]; };
  api.shownJoints = function () {
    return estimate.joints.map(function (m) {
      return estimate.group.visible && m.visible ? [m.position.x, m.position.y, m.position.z] : null;
    });
  };
  api.show = show;
  show(0);
  renderer.render(scene, camera);
  requestAnimationFrame(tick);
  api.ready = true;
})();
