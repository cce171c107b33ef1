// The built-in hat plugin's hat line as the head turns: a beanie (its cuff's lower edge is the hat line) on
// real photos turned up to about 35 degrees, their mirror images, and stills of a real clip (each frame
// tracked as a photo). References that do not come from the plugin: the head model's anchors
// (truesize-tryon/plugin headAnchor: the forehead, the ear tops) projected with the frame's intrinsics, and
// the 13 mm above the ears. Screenshots: /tmp/shots/hat-beanie-*.png.
import { headAnchor } from '/dist/plugin.js';
import { assert } from './helpers/assert.js';
import { loadImage } from './helpers/images.js';
import { mjpegFrames } from './helpers/real-clips.js';
import { BEANIE, CLIP, FRONTAL, GROUP, TURNED, drawn, landmark, project, pxScale, retrack, screenshot, still, tryOn, yawDeg } from './helpers/hat.js';
import { fitTo } from './helpers/viewer.js';

describe('hat plugin: the hat line follows the head (real MediaPipe, real WebGL)', function () {
  this.timeout(600000);

  it('beanie: the hat line stays within 5 mm of the head model\'s forehead anchor as the head turns (photos and clip stills)', async () => {
    const group = await loadImage(GROUP);
    const frames = await mjpegFrames(CLIP);
    const clipStill = async (k) => URL.createObjectURL(new Blob([frames[k]], { type: 'image/jpeg' }));
    const cases = [
      ['frontal', FRONTAL],
      ['turned', TURNED],
      ['turned-mirrored', await still(TURNED, { mirror: true })],
      ['group-man', await still(group, { crop: { x: 860, y: 150, w: 420, h: 560 }, width: 600 })],
      ['group-man-mirrored', await still(group, { crop: { x: 860, y: 150, w: 420, h: 560 }, width: 600, mirror: true })],
      ['group-woman', await still(group, { crop: { x: 0, y: 100, w: 420, h: 560 }, width: 600 })],
      ...[0, 25, 50, 100, 150, 200].map((k) => [`clip-${k}`, k]),
    ];
    const rows = [];
    const sideSpans = [];
    // One viewer for every case (one tracking worker, one model load), sized to each image's aspect.
    let viewer = null, img = null;
    try {
      for (const [name, src] of cases) {
        const url = typeof src === 'number' ? await clipStill(src) : src;
        img = await loadImage(url);
        if (!viewer) {
          ({ viewer } = await tryOn(url, BEANIE));
        } else {
          fitTo(viewer, img);
          const detail = await retrack(viewer, () => { viewer.src = url; });
          assert(detail.faceFound, `a face on ${name}`);
          // The layout follows a new size on the next animation frames.
          await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
        }
        const face = viewer.frameState.face;
        const d = drawn(await screenshot(viewer, img, `beanie-${name}`));
        const anchor = headAnchor(face, 'forehead');
        const a = project(viewer, img, anchor);
        const edge = d.lowestIn(a.x);
        assert(edge !== null, `${name}: the beanie is drawn at the forehead anchor's column`);
        // Image px to mm at the anchor's depth (along the image's vertical).
        const mm = ((edge - a.y) / pxScale(viewer, img)) * (anchor.z / viewer.frameState.intrinsics.fy);
        const brow = (landmark(viewer, img, 105).y + landmark(viewer, img, 334).y) / 2;
        // The side: 13 mm (issue 12's hat line) above the near ear's top anchor, along the head's up axis.
        const r = face.pose.rotation;
        const up = { x: r[1], y: r[4], z: r[7] };
        const ears = ['earTopLeft', 'earTopRight'].map((n) => headAnchor(face, n));
        const ear = ears[0].z < ears[1].z ? ears[0] : ears[1];
        const side = { x: ear.x + 13 * up.x, y: ear.y + 13 * up.y, z: ear.z + 13 * up.z };
        const sp = project(viewer, img, side);
        // Not where that column runs down the hat's silhouette side: there one pixel to the side moves the
        // lowest drawn pixel by several (the group-man-mirrored still read -1.2 or -6.0 mm as the face scale
        // moved by 0.5 %). The 7 columns around it must end within 6 px of each other (steeper than 45 degrees
        // is the side, not the cuff's lower edge); else the side is not measured on that case.
        const near = [-3, -2, -1, 0, 1, 2, 3].map((dx) => d.lowestIn(sp.x + dx));
        const ends = near.filter((y) => y !== null);
        const onSide = ends.length < near.length || Math.max(...ends) - Math.min(...ends) > 6;
        const sideEdge = onSide ? null : near[3];
        sideSpans.push(`${name} ${ends.length ? Math.max(...ends) - Math.min(...ends) : '-'}`);
        const sideMm = sideEdge === null ? NaN : ((sideEdge - sp.y) / pxScale(viewer, img)) * (side.z / viewer.frameState.intrinsics.fy);
        rows.push({ name, yaw: yawDeg(face), mm, sideMm, edge, anchorY: a.y, brow, scale: face.modelScale });
        assert(edge < brow, `${name}: the cuff ends above the brows (${edge} vs ${brow.toFixed(0)})`);
      }
    } finally {
      viewer?.remove();
    }
    console.log(`near-side column spans (px): ${sideSpans.join(', ')}`);
    console.log('beanie hat line vs the forehead anchor:\n' + rows.map((r) => `  ${r.name.padEnd(20)} yaw ${r.yaw.toFixed(1).padStart(6)} deg  modelScale ${r.scale.toFixed(3)}  front ${r.mm >= 0 ? '+' : ''}${r.mm.toFixed(2)} mm, near side ${r.sideMm >= 0 ? '+' : ''}${r.sideMm.toFixed(2)} mm (px: edge ${r.edge}, anchor ${r.anchorY.toFixed(1)}, brows ${r.brow.toFixed(0)})`).join('\n'));
    for (const r of rows) {
      assert(Math.abs(r.mm) <= 5, `${r.name} (yaw ${r.yaw.toFixed(0)} deg): the hat line is ${r.mm.toFixed(1)} mm from the forehead anchor`);
      // The side is measurable where the hat reaches the ear's column: not where the face scale makes the
      // head model larger than the size (face scale 1.12-1.31 on the group photo and the hand-covered clip
      // stills: a 640-730 mm head model round a 565 mm hat).
      if (Number.isFinite(r.sideMm)) assert(Math.abs(r.sideMm) <= 5, `${r.name} (yaw ${r.yaw.toFixed(0)} deg): the hat line is ${r.sideMm.toFixed(1)} mm from 13 mm above the near ear`);
    }
    const sides = rows.filter((r) => Number.isFinite(r.sideMm));
    assert(sides.length >= 6 && sides.some((r) => Math.abs(r.yaw) > 25), `the near side is measured on ${sides.length} cases, turned ones among them`);
    const maxYaw = Math.max(...rows.map((r) => Math.abs(r.yaw)));
    assert(maxYaw > 30, `the cases turn the head (up to ${maxYaw.toFixed(0)} deg)`);
  });

});
