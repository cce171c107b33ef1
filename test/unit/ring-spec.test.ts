/** The ring product spec: rejections are TryOnError('invalid-spec') naming the JSON path. */
import { TryOnError } from '../../src/core/errors.js';
import { validateRing } from '../../src/items/ring/spec.js';
import ring from '../../src/items/ring/index.js';
import { loadItemPlugin } from '../../src/items/registry.js';
import type { SpecWarning } from '../../src/items/spec-validation.js';

const spec = (extra: Record<string, unknown> = {}) => ({
  type: 'ring', id: 'band-1', sizeSystem: 'us', sizes: [{ id: 'us-6', size: 6 }, { id: 'us-9', size: 9 }], ...extra,
});

function expectInvalid(input: unknown, path: string, message?: RegExp): void {
  let error: unknown;
  try {
    ring.validate(input);
  } catch (e) {
    error = e;
  }
  expect(error).toBeInstanceOf(TryOnError);
  const e = error as TryOnError;
  expect(e.code).toBe('invalid-spec');
  expect(e.path).toBe(path);
  expect(e.message).toContain(path);
  if (message) expect(e.message).toMatch(message);
}

describe('validateRing', () => {
  it('normalises a minimal spec: ring finger, any hand, comfort band, inner diameters from the system', () => {
    const p = validateRing(spec());
    expect(p.finger).toBe('ring');
    expect(p.hand).toBe('any');
    expect(p.band).toEqual({ width: 3, thickness: 1.6, profile: 'comfort', color: '#d4af37', metalness: 1, roughness: 0.25 });
    expect(p.sizes[0]!.innerDiameter).toBeCloseTo(16.5068, 4);
    expect(p.sizes[1]!.innerDiameter).toBeCloseTo(18.9452, 4);
    expect(p.sizes[0]!.label).toBe('US 6');
    expect(p.fit.position).toBe(0.5);
    expect(p.fit.anchor).toBe('webs');
  });
  it('reads the other systems', () => {
    expect(validateRing(spec({ sizeSystem: 'eu', sizes: [{ id: '52', size: 52 }] })).sizes[0]!.innerDiameter).toBeCloseTo(52 / Math.PI, 9);
    expect(validateRing(spec({ sizeSystem: 'uk', sizes: [{ id: 'm', size: 'M½' }] })).sizes[0]!.innerDiameter).toBeCloseTo((37.8 + 12.5 * Math.PI * 0.4064) / Math.PI, 6);
    expect(validateRing(spec({ sizeSystem: 'jp', sizes: [{ id: '9', size: 9 }] })).sizes[0]!.innerDiameter).toBeCloseTo(13 + 8 / 3, 9);
  });
  it('rejects an unknown size system', () => expectInvalid(spec({ sizeSystem: 'fr' }), 'sizeSystem', /"us", "eu", "uk", "jp"/));
  it('rejects a size outside its system', () => {
    expectInvalid(spec({ sizes: [{ id: 'a', size: 6 }, { id: 'b', size: 17 }] }), 'sizes[1].size', /outside the US ring sizes/);
    expectInvalid(spec({ sizeSystem: 'uk', sizes: [{ id: 'a', size: 'Z+9' }] }), 'sizes[0].size', /outside the UK/);
    expectInvalid(spec({ sizeSystem: 'uk', sizes: [{ id: 'a', size: 7 }] }), 'sizes[0].size', /letter size/);
    expectInvalid(spec({ sizeSystem: 'jp', sizes: [{ id: 'a', size: 40 }] }), 'sizes[0].size', /outside the JP/);
    expectInvalid(spec({ sizes: [{ id: 'a' }] }), 'sizes[0].size', /required/);
  });
  it('rejects a band thinner than 0.5 mm', () => {
    expectInvalid(spec({ band: { thickness: 0.4 } }), 'band.thickness', /thinner than 0.5 mm/);
    expect(validateRing(spec({ band: { thickness: 0.5 } })).band.thickness).toBe(0.5);
  });
  it('rejects bad band, stone, finger, hand and fit fields with their paths', () => {
    expectInvalid(spec({ band: { profile: 'round' } }), 'band.profile');
    expectInvalid(spec({ band: { width: 0.2 } }), 'band.width');
    expectInvalid(spec({ stone: { diameter: 40 } }), 'stone.diameter');
    expectInvalid(spec({ finger: 'pinky' }), 'finger');
    expectInvalid(spec({ hand: 'both' }), 'hand');
    expectInvalid(spec({ fit: { position: 0.95 } }), 'fit.position');
    expectInvalid(spec({ fit: { anchor: 'knuckle' } }), 'fit.anchor');
  });
  it('a glTF declares its units and inner diameter; one that is not a ring size in those units is rejected', () => {
    const p = ring.validate(spec({ model: { url: 'ring.glb', units: 'm', innerDiameter: 0.0165 } }));
    expect(p.model).toEqual({ url: 'ring.glb', units: 'm', innerDiameter: 0.0165 });
    expectInvalid(spec({ model: { url: 'ring.glb', units: 'mm', innerDiameter: 0.0165 } }), 'model.innerDiameter', /check model.units/);
    expectInvalid(spec({ model: { url: 'ring.glb', innerDiameter: 16 } }), 'model.units');
  });
  it('warns about misspelt fields', () => {
    const warnings: SpecWarning[] = [];
    validateRing(spec({ band: { thicknes: 2 } }), (w) => warnings.push(w));
    expect(warnings.map((w) => [w.path, w.suggestion])).toEqual([['band.thicknes', 'thickness']]);
  });
  it('needs one hand (two when the spec names one) and the hand images to measure or to find the webs', () => {
    expect(ring.needs(validateRing(spec()))).toEqual({ hands: 1, handImages: true });
    // The webs place the band (fit.anchor 'webs', the default) from the hand's image even without measuring.
    expect(ring.needs(validateRing(spec({ hand: 'left', measure: 'off' })))).toEqual({ hands: 2, handImages: true });
    expect(ring.needs(validateRing(spec({ hand: 'left', measure: 'off', fit: { anchor: 'landmarks' } })))).toEqual({ hands: 2 });
  });
  it('is a built-in type', async () => {
    const plugin = await loadItemPlugin('ring');
    expect(plugin.type).toBe('ring');
    expect(plugin.sizes(plugin.validate(spec())).map((s) => s.description)).toEqual(['US 6 · 16.51 mm inside', 'US 9 · 18.95 mm inside']);
  });
});
