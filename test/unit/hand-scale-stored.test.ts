/**
 * A stored hand scale read back for the tracker (src/elements/viewer/measurements-controller.ts
 * `handScaleFromStored`): one stored with its average palm is rebased onto today's, one stored before the
 * world hand was brought to one size (no `worldPalmMm`) keeps its factor with a wider error.
 */
import { describe, expect, it } from '@jest/globals';
import { LEGACY_HAND_SCALE_ERROR, handScaleFromStored } from '../../src/elements/viewer/measurements-controller.js';
import { WORLD_PALM_MM } from '../../src/tracking/hand/world-size.js';

const stored = { factor: 1.05, expectedError: 0.02, source: 'card' as const, measuredAt: '2026-12-18T00:00:00Z' };

describe('handScaleFromStored', () => {
  it('a scale with today\'s average palm is used as stored', () => {
    expect(handScaleFromStored({ ...stored, worldPalmMm: WORLD_PALM_MM })).toEqual({ source: 'card', factor: 1.05, expectedError: 0.02 });
  });
  it('a scale relative to another average palm keeps the hand\'s size in mm', () => {
    const s = handScaleFromStored({ ...stored, worldPalmMm: WORLD_PALM_MM * 1.1 });
    expect(s.factor * WORLD_PALM_MM).toBeCloseTo(1.05 * WORLD_PALM_MM * 1.1, 9);
    expect(s.expectedError).toBe(0.02);
  });
  it('a scale stored before (no worldPalmMm) keeps its factor, its error widened by 8 % in quadrature', () => {
    const s = handScaleFromStored(stored);
    expect(s.factor).toBe(1.05);
    expect(LEGACY_HAND_SCALE_ERROR).toBe(0.08);
    expect(s.expectedError).toBeCloseTo(Math.hypot(0.02, 0.08), 12);
  });
});
