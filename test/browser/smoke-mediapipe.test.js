// Foundation smoke test: WebGL2 through SwiftShader, real MediaPipe FaceLandmarker from the local asset base,
// and Chromium's fake camera. If this fails, most other browser tests will too: read its message first.
import { assert, assertBetween, assertEqual } from './helpers/assert.js';
import { loadImage, lumaStats, toImageData } from './helpers/images.js';
import { createFaceLandmarker } from './helpers/mediapipe.js';

async function openFakeCamera() {
  const stream = await navigator.mediaDevices.getUserMedia({ video: true });
  const video = document.createElement('video');
  video.muted = true;
  video.playsInline = true;
  video.srcObject = stream;
  await video.play();
  await new Promise((resolve) => video.requestVideoFrameCallback(resolve));
  return { stream, video, stop: () => stream.getTracks().forEach((t) => t.stop()) };
}

describe('browser foundation', () => {
  it('has WebGL2 (SwiftShader) that clears and reads back pixels', () => {
    const canvas = document.createElement('canvas');
    canvas.width = 4;
    canvas.height = 4;
    const gl = canvas.getContext('webgl2', { preserveDrawingBuffer: true });
    assert(gl, 'no webgl2 context: Chromium needs --use-angle=swiftshader --enable-unsafe-swiftshader');
    gl.clearColor(1, 0.5, 0, 1);
    gl.clear(gl.COLOR_BUFFER_BIT);
    const px = new Uint8Array(4);
    gl.readPixels(1, 1, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
    assertEqual(gl.getError(), gl.NO_ERROR, 'gl error');
    assertEqual(px[0], 255, 'red');
    assertBetween(px[1], 127, 128, 'green');
    assertEqual(px[2], 0, 'blue');
    assertEqual(px[3], 255, 'alpha');
    const dbg = gl.getExtension('WEBGL_debug_renderer_info');
    console.log('WebGL2 renderer:', dbg ? gl.getParameter(dbg.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER));
  });

  it('fake camera gives a 640x480 track whose frames are real pixels', async () => {
    const cam = await openFakeCamera();
    try {
      const [track] = cam.stream.getVideoTracks();
      const { width, height } = track.getSettings();
      assertEqual(width, 640, 'track width');
      assertEqual(height, 480, 'track height');
      assertEqual(cam.video.videoWidth, 640, 'video width');
      assertEqual(cam.video.videoHeight, 480, 'video height');
      const { mean, std } = lumaStats(toImageData(cam.video));
      // the clip is dim (mean luma about 30) but far from uniform; Chromium's built-in test pattern would differ
      assert(std > 10, `camera frame looks uniform (luma std ${std.toFixed(1)}): is --use-file-for-fake-video-capture set?`);
      assertBetween(mean, 5, 200, 'mean luma');
    } finally {
      cam.stop();
    }
  });

  describe('MediaPipe FaceLandmarker (CPU delegate, IMAGE mode, local wasm and model)', () => {
    let landmarker;
    before(async () => {
      landmarker = await createFaceLandmarker({
        numFaces: 2,
        outputFaceBlendshapes: true,
        outputFacialTransformationMatrixes: true,
      });
    });
    after(() => landmarker?.close());

    it('finds exactly one frontal face with 478 landmarks on a portrait', async () => {
      const r = landmarker.detect(await loadImage('/assets/media/faces/face_frontal_obama_pd.jpg'));
      assertEqual(r.faceLandmarks.length, 1, 'faces');
      const lm = r.faceLandmarks[0];
      assertEqual(lm.length, 478, 'landmarks (468 mesh + 10 iris)');
      for (const p of lm) assert(p.x > 0 && p.x < 1 && p.y > 0 && p.y < 1, `landmark outside the image: ${JSON.stringify(p)}`);
      const xs = lm.map((p) => p.x);
      assertBetween(Math.max(...xs) - Math.min(...xs), 0.15, 0.5, 'face width / image width');
      assertEqual(r.faceBlendshapes[0].categories.length, 52, 'blendshapes');
      const m = r.facialTransformationMatrixes[0].data; // column-major 4x4, rotation + translation (cm)
      assertEqual(m.length, 16, 'matrix size');
      const yawDeg = (Math.asin(Math.max(-1, Math.min(1, m[8]))) * 180) / Math.PI;
      assertBetween(yawDeg, -10, 10, 'yaw of a frontal portrait (MANIFEST: about 2 deg)');
    });

    it('finds no face on a thumbs-up hand photo', async () => {
      const r = landmarker.detect(await loadImage('/assets/media/hands/hand_thumb_up.jpg'));
      assertEqual(r.faceLandmarks.length, 0, 'faces');
    });
    // Not asserted: on hands/hand_raised_inner_wrist_videoframe.jpg the face landmarker reports a false face
    // (seen here too, 478 points on the hand); gate faces by score and size when both trackers run.

    it('finds the face in a fake-camera frame', async () => {
      const cam = await openFakeCamera();
      try {
        const r = landmarker.detect(toImageData(cam.video));
        assertEqual(r.faceLandmarks.length, 1, 'faces in the camera frame (MANIFEST: face in every frame)');
      } finally {
        cam.stop();
      }
    });
  });
});
