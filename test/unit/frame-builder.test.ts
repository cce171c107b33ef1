/**
 * The frame builder's pose filters run on the tracker's task clock (TrackerResult.taskTimestamp), not on the
 * frames' wall-clock timestamps: a still photo's frames are tracked whenever the machine gets to them, and
 * its pose must come out the same every time. Real face landmarks (test/fixtures/face-landmarks-sequence.json,
 * recorded MediaPipe output of a 640x480 clip) stand in for the worker.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { FrameBuilder, type FrameInputs } from '../../src/session/frame-builder.js';
import { NO_NEEDS } from '../../src/session/tracker-host.js';
import { priorIntrinsics } from '../../src/math/camera.js';
import { STILL_FRAME_MS, type TrackerResult } from '../../src/tracking/protocol.js';

const sequence = JSON.parse(readFileSync(join(process.cwd(), 'test/fixtures/face-landmarks-sequence.json'), 'utf8')) as {
  width: number; height: number; frames: { t_ms: number; landmarks: number[][] }[];
};

const inputs: FrameInputs = {
  intrinsics: priorIntrinsics(sequence.width, sequence.height),
  intrinsicsSource: 'prior',
  irisDiameterMm: 11.7,
  scale: { source: 'iris', expectedError: 0.05 },
  needs: { ...NO_NEEDS, face: true },
};

function result(frame: number, timestamp: number, taskTimestamp: number): TrackerResult {
  const landmarks = new Float32Array(sequence.frames[frame]!.landmarks.flatMap((p) => [p[0]!, p[1]!, p[2] ?? 0]));
  return {
    type: 'result', id: frame, timestamp, taskTimestamp, width: sequence.width, height: sequence.height,
    faces: [{ landmarks }], hands: [], poses: [], taskMs: {},
    meanLuma: null, lightNormalized: false, inferenceMs: 1,
  };
}

/**
 * A still's 15 frames as the session sends them: the landmarks of one tracked frame that settle over the
 * first few (here the clip's frames 0-4, then frame 4 again), wall-clock times as the machine's load gives them.
 */
function trackStill(wallGaps: readonly number[], taskClock: 'task' | 'wall'): number[] {
  const builder = new FrameBuilder();
  let wall = 1000, task = 0, last: number[] = [];
  for (let i = 0; i < 15; i++) {
    wall += wallGaps[i % wallGaps.length]!;
    task += STILL_FRAME_MS;
    const built = builder.build(result(Math.min(i, 4), wall, taskClock === 'task' ? task : wall), inputs);
    const face = built.frame.face;
    if (face) last = [...face.pose.rotation, face.pose.translation.x, face.pose.translation.y, face.pose.translation.z];
  }
  return last;
}

describe('FrameBuilder: pose filters on the task clock', () => {
  const idle = [33, 35, 31, 34];
  const busy = [120, 15, 260, 40, 90];

  it('gives a still the same pose whatever the wall-clock times of its frames', () => {
    const a = trackStill(idle, 'task');
    const b = trackStill(busy, 'task');
    expect(a).toHaveLength(12);
    a.forEach((v, i) => expect(b[i]).toBeCloseTo(v, 9));
  });

  it('would not on the wall clock (the filter depends on the spacing: the test above can fail)', () => {
    const a = trackStill(idle, 'wall');
    const b = trackStill(busy, 'wall');
    expect(a).toHaveLength(12);
    const largest = Math.max(...a.map((v, i) => Math.abs(v - b[i]!)));
    expect(largest).toBeGreaterThan(0.01);
  });
});
