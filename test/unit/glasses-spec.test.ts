/** The glasses product spec: every rejection is a TryOnError('invalid-spec') whose `path` names the field. */
import { TryOnError } from '../../src/core/errors.js';
import { validateGlasses } from '../../src/items/glasses/spec.js';
import { loadItemPlugin } from '../../src/items/registry.js';
import { editDistance, nearestName, type SpecWarning } from '../../src/items/spec-validation.js';

const SIZE_A = { id: '52', lensWidth: 52, bridgeWidth: 18, templeLength: 140, frameWidth: 134, lensHeight: 40 };
const SIZE_B = { id: '55', lensWidth: 55, bridgeWidth: 18, templeLength: 145, frameWidth: 140, lensHeight: 42 };
const spec = (extra: Record<string, unknown> = {}) => ({ type: 'glasses', id: 'aviator-1', units: 'mm', sizes: [SIZE_A, SIZE_B], ...extra });

function rejection(input: unknown): TryOnError {
  try {
    validateGlasses(input);
  } catch (error) {
    expect(error).toBeInstanceOf(TryOnError);
    return error as TryOnError;
  }
  throw new Error('validateGlasses accepted an invalid spec');
}

function expectInvalid(input: unknown, path: string): TryOnError {
  const e = rejection(input);
  expect(e.code).toBe('invalid-spec');
  expect(e.path).toBe(path);
  // The message names the path too, so a merchant can find it in the feed.
  expect(e.message).toContain(path);
  return e;
}

describe('validateGlasses', () => {
  it('normalises a minimal valid spec with the documented defaults', () => {
    const p = validateGlasses(spec());
    expect(p.type).toBe('glasses');
    expect(p.id).toBe('aviator-1');
    expect(p.fit).toEqual({ vertexDistance: 12, pantoscopicTilt: 8, verticalOffset: 0 });
    expect(p.frame).toEqual({ shape: 'rectangle', color: '#1b1b1b', lensColor: '#6b7f8f', lensOpacity: 0.18, rimWidth: 2.6, thickness: 3.5 });
    expect(p.sizes).toHaveLength(2);
    expect(p.sizes[0]).toEqual({ ...SIZE_A, label: '52' });
    expect(p.model).toBeUndefined();
    expect(p.defaultSize).toBeUndefined();
  });

  it('keeps given values, a glTF model and a default size', () => {
    const p = validateGlasses(spec({
      name: 'Aviator', defaultSize: '55',
      frame: { shape: 'aviator', color: '#abc', lensOpacity: 0.5 },
      fit: { vertexDistance: 14, pantoscopicTilt: 0, verticalOffset: -2 },
      model: { url: 'frames/aviator.glb', units: 'm', referenceWidth: 0.14 },
    }));
    expect(p.name).toBe('Aviator');
    expect(p.defaultSize).toBe('55');
    expect(p.frame.shape).toBe('aviator');
    expect(p.frame.color).toBe('#abc');
    expect(p.frame.lensOpacity).toBe(0.5);
    expect(p.fit).toEqual({ vertexDistance: 14, pantoscopicTilt: 0, verticalOffset: -2 });
    expect(p.model).toEqual({ url: 'frames/aviator.glb', units: 'm', referenceWidth: 0.14 });
  });

  it('units defaults to mm; "mm" is accepted', () => {
    const { units: _units, ...noUnits } = spec();
    expect(validateGlasses(noUnits).sizes[0]!.frameWidth).toBe(134);
  });

  it('a missing size field names it: sizes[1].lensWidth', () => {
    const { lensWidth: _lw, ...noLens } = SIZE_B;
    const e = expectInvalid(spec({ sizes: [SIZE_A, noLens] }), 'sizes[1].lensWidth');
    expect(e.message).toMatch(/required/);
  });

  it.each([0, -3, Number.NaN, Number.POSITIVE_INFINITY, '52'])('a non-positive or non-numeric length (%p) is rejected', (bad) => {
    expectInvalid(spec({ sizes: [SIZE_A, { ...SIZE_B, bridgeWidth: bad }] }), 'sizes[1].bridgeWidth');
  });

  it.each(['cm', 'in', 'm', 42])('sizes in other units (%p) are rejected at `units`', (units) => {
    const e = expectInvalid(spec({ units }), 'units');
    expect(e.message).toMatch(/millimetres/);
  });

  it('a duplicate size id is rejected at the second one', () => {
    expectInvalid(spec({ sizes: [SIZE_A, { ...SIZE_B, id: '52' }] }), 'sizes[1].id');
  });

  it('a frame narrower than two lenses and the bridge is rejected', () => {
    // 2 x 55 + 18 = 128 mm of lenses and bridge cannot fit in 120 mm.
    const e = expectInvalid(spec({ sizes: [SIZE_A, { ...SIZE_B, frameWidth: 120 }] }), 'sizes[1].frameWidth');
    expect(e.message).toContain('128');
    // Exactly lenses + bridge is allowed (no end pieces).
    expect(validateGlasses(spec({ sizes: [SIZE_A, { ...SIZE_B, frameWidth: 128 }] })).sizes[1]!.frameWidth).toBe(128);
  });

  it('a frame far wider than its lenses (a unit slip) is rejected', () => {
    expectInvalid(spec({ sizes: [{ ...SIZE_A, frameWidth: 1340 }] }), 'sizes[0].frameWidth');
  });

  it.each(['red', '#12345', '#ggg', 'rgb(0,0,0)', 12])('a bad colour (%p) is rejected with its path', (c) => {
    expectInvalid(spec({ frame: { color: c } }), 'frame.color');
    expectInvalid(spec({ frame: { lensColor: c } }), 'frame.lensColor');
  });

  it('out-of-range fit values, bad shapes and model units are rejected with their paths', () => {
    expectInvalid(spec({ fit: { vertexDistance: 40 } }), 'fit.vertexDistance');
    expectInvalid(spec({ fit: { pantoscopicTilt: -30 } }), 'fit.pantoscopicTilt');
    expectInvalid(spec({ frame: { shape: 'cat-eye' } }), 'frame.shape');
    expectInvalid(spec({ frame: { lensOpacity: 2 } }), 'frame.lensOpacity');
    expectInvalid(spec({ model: { url: 'a.glb', units: 'ft', referenceWidth: 1 } }), 'model.units');
    expectInvalid(spec({ model: { url: 'a.glb', units: 'mm' } }), 'model.referenceWidth');
  });

  it('structural errors: not an object, no sizes, a size that is not an object, a bad default size', () => {
    expectInvalid(null, '');
    expectInvalid(spec({ sizes: [] }), 'sizes');
    expectInvalid(spec({ sizes: [SIZE_A, 7] }), 'sizes[1]');
    expectInvalid(spec({ sizes: [SIZE_A, { ...SIZE_B, id: '' }] }), 'sizes[1].id');
    expectInvalid(spec({ defaultSize: '99' }), 'defaultSize');
    expectInvalid(spec({ type: 'hat' }), 'type');
    expectInvalid(spec({ id: 3 }), 'id');
  });
});

describe('loadItemPlugin', () => {
  it.each(['sunglasses', undefined, 42])('an unknown type (%p) rejects with invalid-spec at `type`', async (type) => {
    const error = await loadItemPlugin(type).then(
      () => null,
      (e: unknown) => e,
    );
    expect(error).toBeInstanceOf(TryOnError);
    expect((error as TryOnError).code).toBe('invalid-spec');
    expect((error as TryOnError).path).toBe('type');
    expect((error as TryOnError).message).toMatch(/registerItemType/);
  });

  it('the built-in glasses plugin loads lazily and validates its spec', async () => {
    const plugin = await loadItemPlugin('glasses');
    expect(plugin.type).toBe('glasses');
    const product = plugin.validate(spec());
    expect(plugin.needs(product)).toEqual({ face: true });
    expect(plugin.sizes(product).map((s) => s.id)).toEqual(['52', '55']);
    expect(plugin.sizes(product)[0]!.description).toContain('52-18-140');
    expect(() => plugin.validate(spec({ units: 'cm' }))).toThrow(TryOnError);
  });
});

describe('unknown spec fields', () => {
  const collect = (input: unknown) => {
    const warnings: SpecWarning[] = [];
    const product = validateGlasses(input, (w) => warnings.push(w));
    return { product, warnings };
  };

  it('accepts a spec with a misspelt optional field and names its path and the nearest known name', () => {
    // `templeLength` is present (so the size is valid) and a second, misspelt copy sits beside it.
    const { product, warnings } = collect(spec({ sizes: [{ ...SIZE_A, templeLenght: 150 }, SIZE_B], frame: { lensOpactiy: 0.5 }, fit: { vertexDistanse: 14 } }));
    expect(product.sizes[0]!.templeLength).toBe(140);
    expect(product.frame.lensOpacity).toBe(0.18);
    const byPath = Object.fromEntries(warnings.map((w) => [w.path, w.suggestion ?? null]));
    // templeLength is present, so the copy beside it is unknown without a suggestion
    expect(byPath).toEqual({ 'frame.lensOpactiy': 'lensOpacity', 'sizes[0].templeLenght': null, 'fit.vertexDistanse': 'vertexDistance' });
    for (const w of warnings) {
      expect(w.code).toBe('unknown-spec-field');
      expect(w.message).toContain(w.path);
    }
  });

  it('suggests the nearest name the validator looked for and did not find', () => {
    const noTemple = { id: 'x', lensWidth: 52, bridgeWidth: 18, frameWidth: 134, lensHeight: 40 };
    // templeLength is required: the spec is rejected, and the error points at the misspelling
    const e = expectInvalid(spec({ sizes: [{ ...noTemple, templeLenght: 140 }] }), 'sizes[0].templeLength');
    expect(e.message).toContain('"templeLenght" at sizes[0].templeLenght');
    expect(e.message).toContain('misspelling of "templeLength"');
    // an optional field: accepted, the default applies, the warning names the intended field
    const { product, warnings } = collect(spec({ defaultSise: '55', frame: { colour: '#ff0000', Shape: 'round' } }));
    expect(product.frame.color).toBe('#1b1b1b');
    const byPath = Object.fromEntries(warnings.map((w) => [w.path, w.suggestion]));
    expect(byPath).toEqual({ defaultSise: 'defaultSize', 'frame.colour': 'color', 'frame.Shape': 'shape' });
  });

  it('does not warn for a clean spec, and gives no suggestion for a name far from every known one', () => {
    expect(collect(spec({ name: 'Aviator', frame: { shape: 'round' }, fit: { vertexDistance: 13 } })).warnings).toEqual([]);
    const { warnings } = collect(spec({ merchantSku: 'A-123' }));
    expect(warnings).toHaveLength(1);
    expect(warnings[0]!.path).toBe('merchantSku');
    expect(warnings[0]!.suggestion).toBeUndefined();
  });

  it('measures edit distance with adjacent transpositions, case-insensitively', () => {
    expect(editDistance('templeLenght', 'templeLength')).toBe(1);
    expect(editDistance('lenswidth', 'lensWidth')).toBe(0);
    expect(editDistance('kitten', 'sitting')).toBe(3);
    expect(nearestName('brigdeWidth', ['lensWidth', 'bridgeWidth', 'frameWidth'])).toBe('bridgeWidth');
    expect(nearestName('abc', ['xyz'])).toBeUndefined();
  });

  it('reaches the plugin contract: validate(spec, onWarning)', async () => {
    const plugin = await loadItemPlugin('glasses');
    const warnings: SpecWarning[] = [];
    plugin.validate(spec({ sizes: [{ ...SIZE_A, lensHieght: 3 }] }), (w) => warnings.push(w));
    expect(warnings.map((w) => w.path)).toEqual(['sizes[0].lensHieght']);
    expect(warnings[0]!.suggestion).toBeUndefined(); // lensHeight is present, so it is no candidate
  });
});
