/* ompl_grasp tools: the static parts of the HTML report page (HtmlReportPage.h). */
#include "HtmlReportPage.h"

namespace ompl_grasp
{
    namespace tools
    {
        namespace html_page
        {
            const char *const kStyle = R"CSS(
html, body { margin: 0; height: 100%; overflow: hidden; font: 13px/1.35 sans-serif; color: #222; }
#view { position: absolute; left: 0; top: 0; right: 340px; bottom: 44px; background: #eef1f5; }
#view canvas { display: block; }
#controls { position: absolute; left: 0; right: 340px; bottom: 0; height: 44px; display: flex; align-items: center;
            gap: 10px; padding: 0 10px; box-sizing: border-box; background: #fafbfc; border-top: 1px solid #ccd; }
#controls input[type=range] { flex: 1; }
#time { font-variant-numeric: tabular-nums; min-width: 150px; }
#phase { min-width: 70px; color: #555; }
#panel { position: absolute; right: 0; top: 0; bottom: 0; width: 340px; overflow-y: auto; box-sizing: border-box;
         padding: 8px 12px; background: #fff; border-left: 1px solid #ccd; }
h1 { font-size: 17px; margin: 2px 0 8px; }
h2 { font-size: 14px; margin: 14px 0 4px; border-bottom: 1px solid #dde; }
table { border-collapse: collapse; width: 100%; }
th { width: 45%; text-align: left; font-weight: normal; color: #555; padding: 1px 6px 1px 0; white-space: nowrap; vertical-align: top; }
td { padding: 1px 0; word-break: break-all; }
.result { font-weight: bold; padding: 4px 8px; border-radius: 4px; }
.result.ok { background: #d8f0d8; color: #1d6b1d; }
.result.fail { background: #f6d6d6; color: #8b1a1a; }
.big { margin: 4px 0; }
.bar { display: flex; height: 14px; background: #eee; border-radius: 3px; overflow: hidden; margin: 4px 0; }
.bar span { display: block; height: 100%; }
.legend i { display: inline-block; width: 10px; height: 10px; margin-right: 5px; vertical-align: -1px; }
.cmp { display: flex; align-items: center; gap: 6px; }
.cmp em { font-style: normal; width: 80px; color: #555; }
.cmp .bar { flex: 1; }
#nogl { position: absolute; left: 20px; top: 20px; color: #8b1a1a; }
)CSS";

            /** Installed first: any error (including a failure to create the WebGL context) is recorded. */
            const char *const kErrorHook = R"JS(
window.onerror = function (message) {
    document.body.setAttribute('data-status', 'error: ' + message);
    var el = document.getElementById('nogl');
    if (el) el.textContent = 'Error: ' + message;
};
)JS";

            const char *const kMain = R"JS(
(function () {
    'use strict';
    var D = OMPL_GRASP_DATA;
    var S = 1e-4;  // fixed-point unit of poses and tree points
    var view = document.getElementById('view');
    var renderer = new THREE.WebGLRenderer({ antialias: true });
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.setClearColor(0xeef1f5);
    view.appendChild(renderer.domElement);

    var scene = new THREE.Scene();
    var camera = new THREE.PerspectiveCamera(45, 1, 0.005, 200);
    camera.up.set(0, 0, 1);  // world z is up
    var hemi = new THREE.HemisphereLight(0xffffff, 0x8090a0, 0.75);
    hemi.position.set(0, 0, 1);
    scene.add(hemi);
    var sun = new THREE.DirectionalLight(0xffffff, 0.55);
    sun.position.set(2, -1.5, 4);
    scene.add(sun);

    // A mesh geometry in the shape frame S of ompl_grasp (cylinder-like axes along +z).
    function geometryFor(t, d) {
        var g;
        switch (t) {
        case 'box': g = new THREE.BoxBufferGeometry(d[0], d[1], d[2]); break;
        case 'sphere': g = new THREE.SphereBufferGeometry(d[0], 24, 16); break;
        case 'cylinder': g = new THREE.CylinderBufferGeometry(d[1], d[1], d[0], 32); g.rotateX(Math.PI / 2); break;
        case 'cone': g = new THREE.ConeBufferGeometry(d[1], d[0], 32); g.rotateX(Math.PI / 2); break;
        case 'truncated_cone':
            g = new THREE.CylinderBufferGeometry(d[2], d[1], d[0], 32); g.rotateX(Math.PI / 2); break;
        case 'ellipsoid': g = new THREE.SphereBufferGeometry(1, 32, 16); g.scale(d[0], d[1], d[2]); break;
        case 'capsule': {
            var L = d[0], r = d[1], pts = [], n = 8, i, a;
            for (i = 0; i <= n; ++i) {
                a = -Math.PI / 2 + (Math.PI / 2) * i / n;
                pts.push(new THREE.Vector2(r * Math.cos(a), -L / 2 + r * Math.sin(a)));
            }
            for (i = 0; i <= n; ++i) {
                a = (Math.PI / 2) * i / n;
                pts.push(new THREE.Vector2(r * Math.cos(a), L / 2 + r * Math.sin(a)));
            }
            g = new THREE.LatheBufferGeometry(pts, 32); g.rotateX(Math.PI / 2); break;
        }
        default: throw new Error('unknown shape type ' + t);
        }
        return g;
    }
    // A triangle mesh from flat vertex (x y z ...) and index (i j k ...) arrays; normals per vertex (winding of real
    // files may be inconsistent: the material is double-sided).
    function triangleGeometry(v, f) {
        var g = new THREE.BufferGeometry();
        g.setAttribute('position', new THREE.Float32BufferAttribute(v, 3));
        g.setIndex(f);
        g.computeVertexNormals();
        return g;
    }
    function material(color, opacity) {
        var m = new THREE.MeshPhongMaterial({ color: color, side: THREE.DoubleSide, shininess: 30 });
        if (opacity < 1) { m.transparent = true; m.opacity = opacity; m.depthWrite = false; }
        return m;
    }

    var box = new THREE.Box3();
    var tmpBox = new THREE.Box3();

    // scene objects (static)
    var objectGroup = new THREE.Group();
    scene.add(objectGroup);
    D.objects.forEach(function (o) {
        var isTarget = o.id === D.target;
        o.prims.forEach(function (p) {
            // a failed plan shows the obstacles translucent, so that a target inside a cage or a shelf is seen
            var mesh = new THREE.Mesh(p.t === 'mesh' ? triangleGeometry(p.v, p.f) : geometryFor(p.t, p.d),
                                      material(isTarget ? 0xe8833a : 0xa7b1bd, isTarget || D.success ? 1 : 0.35));
            mesh.position.fromArray(p.X.p);
            mesh.quaternion.fromArray(p.X.q);
            mesh.name = o.id;
            objectGroup.add(mesh);
            mesh.updateMatrixWorld(true);
            box.union(tmpBox.setFromObject(mesh));
        });
    });

    // a mesh target's abstraction: the primitives its approach rules come from, translucent over the mesh
    D.abstraction.forEach(function (p) {
        var mesh = new THREE.Mesh(p.t === 'mesh' ? triangleGeometry(p.v, p.f) : geometryFor(p.t, p.d),
                                  material(0x3aa7e8, 0.3));
        mesh.position.fromArray(p.X.p);
        mesh.quaternion.fromArray(p.X.q);
        mesh.name = D.target + ' (abstraction)';
        objectGroup.add(mesh);
    });

    // robot primitives, posed per frame
    var T = D.frames.t, P = D.frames.pose, nl = D.links.length, nf = T.length;
    // parts named "object:..." are moving objects (a conveyor run): orange, hidden while far below the scene
    var movingObject = D.links.map(function (l) { return /^object:/.test(l.name); });
    var drawn = D.links.map(function (l, i) { return nf > 0 && D.frames.drawn[i] === 1; });
    var links = D.links.map(function (l, i) {
        var hand = /bh|finger|palm|hand/i.test(l.name);
        var geometry = l.t === 'mesh' ? triangleGeometry(l.v, l.f) : geometryFor(l.t, l.d);
        var mesh = new THREE.Mesh(geometry, material(movingObject[i] ? 0xe8833a : (hand ? 0x506f9e : 0xd5d9e0), 1));
        mesh.name = l.name;
        mesh.visible = drawn[i];
        scene.add(mesh);
        return mesh;
    });
    var qa = new THREE.Quaternion(), qb = new THREE.Quaternion();
    function poseAt(frame, i, alpha, mesh) {
        var a = (frame * nl + i) * 7, b = a + (alpha > 0 ? nl * 7 : 0);
        mesh.position.set(P[a] * S + (P[b] - P[a]) * S * alpha, P[a + 1] * S + (P[b + 1] - P[a + 1]) * S * alpha,
                          P[a + 2] * S + (P[b + 2] - P[a + 2]) * S * alpha);
        qa.set(P[a + 3], P[a + 4], P[a + 5], P[a + 6]).normalize();
        if (alpha > 0) {
            qb.set(P[b + 3], P[b + 4], P[b + 5], P[b + 6]).normalize();
            qa.slerp(qb, alpha);
        }
        mesh.quaternion.copy(qa);
    }
    var duration = nf > 0 ? T[nf - 1] - T[0] : 0;
    function phaseAt(t) {
        for (var i = D.phases.length - 1; i >= 0; --i)
            if (D.phases[i].start !== null && t >= D.phases[i].start) return D.phases[i].name;
        return '';
    }
    var timeLabel = document.getElementById('time'), phaseLabel = document.getElementById('phase');
    var slider = document.getElementById('slider');
    slider.max = duration > 0 ? duration : 0;
    function setTime(t) {
        if (nf === 0) return;
        var abs = T[0] + t, lo = 0, hi = nf - 1;
        while (hi - lo > 1) { var mid = (lo + hi) >> 1; if (T[mid] <= abs) lo = mid; else hi = mid; }
        var frame = lo, alpha = 0;
        if (nf > 1 && abs >= T[hi]) { frame = hi; }
        else if (nf > 1 && T[hi] > T[lo]) { alpha = Math.min(1, Math.max(0, (abs - T[lo]) / (T[hi] - T[lo]))); }
        for (var i = 0; i < nl; ++i) {
            if (!drawn[i]) continue;
            poseAt(frame, i, frame === nf - 1 ? 0 : alpha, links[i]);
            if (movingObject[i]) links[i].visible = links[i].position.z > -50;
        }
        timeLabel.textContent = 't = ' + abs.toFixed(2) + ' / ' + (nf ? T[nf - 1] : 0).toFixed(2) + ' s';
        phaseLabel.textContent = phaseAt(abs);
    }
    setTime(0);
    links.forEach(function (m, i) {
        if (m.visible && !movingObject[i]) { m.updateMatrixWorld(true); box.union(tmpBox.setFromObject(m)); }
    });

    // grasp: contacts (sphere at the contact, arrow along the normal ending at it) and the grasp frame
    var graspGroup = new THREE.Group();
    scene.add(graspGroup);
    var contactMaterial = new THREE.MeshPhongMaterial({ color: 0xd62728 });
    D.grasp.contacts.forEach(function (c) {
        var s = new THREE.Mesh(new THREE.SphereBufferGeometry(0.006, 16, 12), contactMaterial);
        s.position.fromArray(c.p);
        graspGroup.add(s);
        var n = new THREE.Vector3().fromArray(c.n);
        if (n.lengthSq() > 0) {
            n.normalize();
            var len = 0.05, origin = new THREE.Vector3().fromArray(c.p).addScaledVector(n, -len);
            graspGroup.add(new THREE.ArrowHelper(n, origin, len, 0xd62728, 0.016, 0.009));
        }
    });
    if (D.grasp.valid) {
        var axes = new THREE.AxesHelper(0.06);
        axes.position.fromArray(D.grasp.X.p);
        axes.quaternion.fromArray(D.grasp.X.q);
        graspGroup.add(axes);
    }

    // failed plan: the target marked (a box around it and an arrow down onto it), the grasps found as ghost hands
    if (!D.success) {
        var targetBox = new THREE.Box3();
        objectGroup.children.forEach(function (m) { if (m.name === D.target) targetBox.union(tmpBox.setFromObject(m)); });
        if (!targetBox.isEmpty()) {
            var marker = new THREE.Box3Helper(targetBox.clone().expandByScalar(0.01), 0xd62728);
            marker.name = 'target-marker';
            scene.add(marker);
            var top = targetBox.getCenter(new THREE.Vector3());
            top.z = targetBox.max.z + 0.02;
            var arrowLen = Math.max(0.1, targetBox.getSize(new THREE.Vector3()).length());
            scene.add(new THREE.ArrowHelper(new THREE.Vector3(0, 0, -1), top.clone().add(new THREE.Vector3(0, 0, arrowLen)),
                                            arrowLen, 0xd62728, 0.04, 0.025));
        }
        var ghost = material(0x2a7fd4, 0.35);
        D.found.forEach(function (f) {
            f.hand.forEach(function (h) {
                var l = D.links[h.i];
                var m = new THREE.Mesh(geometryFor(l.t, l.d), ghost);
                m.position.fromArray(h.X.p);
                m.quaternion.fromArray(h.X.q);
                m.name = 'found-grasp';
                graspGroup.add(m);
            });
            var a = new THREE.AxesHelper(0.04);
            a.position.fromArray(f.X.p);
            a.quaternion.fromArray(f.X.q);
            graspGroup.add(a);
        });
    }

    // planner tree: grasp-frame positions
    var treeObject = null;
    if (D.tree.length) {
        var pos = new Float32Array(D.tree.length);
        for (var i = 0; i < D.tree.length; ++i) pos[i] = D.tree[i] * S;
        var tg = new THREE.BufferGeometry();
        tg.setAttribute('position', new THREE.BufferAttribute(pos, 3));
        treeObject = new THREE.Points(tg, new THREE.PointsMaterial({ color: 0x17a398, size: 3, sizeAttenuation: false }));
        scene.add(treeObject);
    }

    // frame the view: everything drawn, seen obliquely from the front right, z up
    if (box.isEmpty()) box.set(new THREE.Vector3(-0.5, -0.5, 0), new THREE.Vector3(0.5, 0.5, 1));
    var center = box.getCenter(new THREE.Vector3());
    var radius = Math.max(0.2, box.getSize(new THREE.Vector3()).length() / 2);
    var grid = new THREE.GridHelper(Math.ceil(radius * 4), Math.ceil(radius * 4) * 5, 0x99a3ad, 0xcfd6dd);
    grid.rotateX(Math.PI / 2);  // into the world xy plane
    grid.position.set(Math.round(center.x), Math.round(center.y), 0);
    scene.add(grid);
    scene.add(new THREE.AxesHelper(0.2));
    // outside the bounding sphere of everything drawn (objects and robot), far enough for the 45 deg view to hold it
    camera.position.copy(center).add(new THREE.Vector3(1.1, -1.5, 0.9).normalize()
                                     .multiplyScalar(radius / Math.sin(Math.PI / 8) * 1.05));
    camera.near = radius / 200; camera.far = radius * 50; camera.updateProjectionMatrix();
    var controls = new THREE.OrbitControls(camera, renderer.domElement);
    controls.target.copy(center);
    controls.update();

    function resize() {
        var w = Math.max(1, view.clientWidth), h = Math.max(1, view.clientHeight);
        renderer.setSize(w, h);
        camera.aspect = w / h;
        camera.updateProjectionMatrix();
    }
    window.addEventListener('resize', resize);
    resize();

    // controls: play/pause, time slider, layer toggles
    var playing = duration > 0, t = 0, last = null;
    var playButton = document.getElementById('play');
    function showPlaying() { playButton.textContent = playing ? 'Pause' : 'Play'; }
    playButton.disabled = !(duration > 0);
    playButton.addEventListener('click', function () {
        playing = !playing;
        if (playing && t >= duration) t = 0;
        showPlaying();
    });
    slider.addEventListener('input', function () { t = parseFloat(slider.value) || 0; playing = false; showPlaying(); });
    window.addEventListener('keydown', function (e) { if (e.key === ' ' && duration > 0) { e.preventDefault(); playButton.click(); } });
    function toggle(id, obj) {
        var box = document.getElementById(id);
        if (!obj) { box.disabled = true; return; }
        box.addEventListener('change', function () { obj.visible = box.checked; });
    }
    toggle('show-tree', treeObject);
    toggle('show-grasp', graspGroup);
    toggle('show-objects', objectGroup);
    // "#t=1.5" in the address shows that time (s from the start), paused
    var hashTime = /(?:^#|&)t=([0-9.eE+-]+)/.exec(window.location.hash);
    if (hashTime && isFinite(parseFloat(hashTime[1]))) {
        t = Math.min(Math.max(0, parseFloat(hashTime[1])), duration);
        playing = false;
        slider.value = t;
    }
    showPlaying();

    // after the first frame: report for automatic checks (distinct colours of the canvas)
    function selfCheck() {
        var gl = renderer.getContext(), w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
        var px = new Uint8Array(w * h * 4), colours = {}, count = 0;
        gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
        for (var k = 0; k < px.length && count < 100000; k += 4 * 7) {
            var key = (px[k] << 16) | (px[k + 1] << 8) | px[k + 2];
            if (!colours[key]) { colours[key] = 1; ++count; }
        }
        document.body.setAttribute('data-render', String(count));
        if (document.body.getAttribute('data-status') === 'loading') document.body.setAttribute('data-status', 'ok');
    }
    var checked = false, holdAtEnd = 1.0;
    function frame(now) {
        if (last === null) last = now;
        var step = Math.min(0.1, Math.max(0, (now - last) / 1000));
        last = now;
        if (playing) {
            t += step;
            if (t > duration + holdAtEnd) t = 0;
            slider.value = Math.min(t, duration);
        }
        setTime(Math.min(t, duration));
        controls.update();
        renderer.render(scene, camera);
        if (!checked) { checked = true; selfCheck(); }
        requestAnimationFrame(frame);
    }
    requestAnimationFrame(frame);
})();
)JS";
        }  // namespace html_page
    }  // namespace tools
}  // namespace ompl_grasp
