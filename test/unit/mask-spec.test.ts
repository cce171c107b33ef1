/** The mask product spec: sizes by width, by face width or by standard name; every rejection names its JSON path. */
import { TryOnError } from '../../src/core/errors.js';
import { STANDARD_MASK_WIDTHS, WIDTH_PER_FACE_BREADTH, validateMask } from '../../src/items/mask/spec.js';
import { loadItemPlugin } from '../../src/items/registry.js';
import type { SpecWarning } from '../../src/items/spec-validation.js';

const spec = (extra: Record<string, unknown> = {}) => ({ type: 'mask', id: 'mask-1', units: 'mm', sizes: [{ id: 'M' }], ...extra });

function expectInvalid(input: unknown, path: string): TryOnError {
  let error: unknown;
  try {
    validateMask(input);
  } catch (e) {
    error = e;
  }
  expect(error).toBeInstanceOf(TryOnError);
  const e = error as TryOnError;
  expect(e.code).toBe('invalid-spec');
  expect(e.path).toBe(path);
  expect(e.message).toContain(path);
  return e;
}

describe('validateMask', () => {
  it('reads a minimal spec with the documented defaults', () => {
    const p = validateMask(spec());
    expect(p.type).toBe('mask');
    expect(p.sizes).toEqual([{ id: 'M', label: 'M', width: 175, from: 'standard' }]);
    expect(p.material).toEqual({ color: '#8fb3d9', pattern: 'pleated', roughness: 0.9 });
    expect(p.fit).toEqual({ standoff: 3, chinWrap: 14 });
  });

  it('has the documented standard widths: child 145, S 160, M 175, L 190 mm', () => {
    expect(STANDARD_MASK_WIDTHS).toEqual({ child: 145, S: 160, M: 175, L: 190 });
    const p = validateMask(spec({ sizes: [{ id: 'child' }, { id: 's' }, { id: 'kids', standard: 'child', label: 'Kids' }, { id: 'l' }] }));
    expect(p.sizes.map((s) => [s.id, s.label, s.width])).toEqual([['child', 'Child', 145], ['s', 'S', 160], ['kids', 'Kids', 145], ['l', 'L', 190]]);
  });

  it('takes a width in mm, or the face breadth a size is made for', () => {
    const p = validateMask(spec({ sizes: [{ id: 'w', width: 182 }, { id: 'f', faceWidth: 140 }] }));
    expect(p.sizes[0]).toEqual({ id: 'w', label: 'w', width: 182, from: 'width' });
    // The M mask (175 mm) fits the canonical face's 153.2 mm breadth: 140 x 175 / 153.2 = 159.9 mm.
    expect(WIDTH_PER_FACE_BREADTH).toBeCloseTo(175 / 153.2, 10);
    expect(p.sizes[1]!.width).toBeCloseTo(159.9, 1);
    expect(p.sizes[1]!.from).toBe('faceWidth');
  });

  it('a texture is shown in its own colours unless a colour is given', () => {
    expect(validateMask(spec({ material: { texture: 'print.png' } })).material).toEqual({ color: '#ffffff', texture: 'print.png', pattern: 'pleated', roughness: 0.9 });
    expect(validateMask(spec({ material: { texture: 'print.png', color: '#101010' } })).material.color).toBe('#101010');
  });

  it('names the JSON path of each bad field', () => {
    expectInvalid(spec({ type: 'glasses' }), 'type');
    expectInvalid(spec({ sizes: [] }), 'sizes');
    expectInvalid(spec({ sizes: [{ id: 'xl' }] }), 'sizes[0].width');
    expectInvalid(spec({ sizes: [{ id: 'M' }, { id: 'a', width: 40 }] }), 'sizes[1].width');
    expectInvalid(spec({ sizes: [{ id: 'a', width: '175' }] }), 'sizes[0].width');
    expectInvalid(spec({ sizes: [{ id: 'a', width: 175, faceWidth: 150 }] }), 'sizes[0].faceWidth');
    expectInvalid(spec({ sizes: [{ id: 'a', faceWidth: 20 }] }), 'sizes[0].faceWidth');
    expectInvalid(spec({ sizes: [{ id: 'a', standard: 'XL' }] }), 'sizes[0].standard');
    expectInvalid(spec({ sizes: [{ id: 'M', label: '' }] }), 'sizes[0].label');
    expectInvalid(spec({ material: [] }), 'material');
    expectInvalid(spec({ material: { color: 'blue' } }), 'material.color');
    expectInvalid(spec({ material: { pattern: 'paisley' } }), 'material.pattern');
    expectInvalid(spec({ material: { roughness: 2 } }), 'material.roughness');
    expectInvalid(spec({ material: { texture: 7 } }), 'material.texture');
    expectInvalid(spec({ fit: { standoff: 0 } }), 'fit.standoff');
    expectInvalid(spec({ fit: { chinWrap: 50 } }), 'fit.chinWrap');
    expectInvalid(spec({ defaultSize: 'L' }), 'defaultSize');
  });

  it('warns about unknown fields with the nearest known name, and still accepts the spec', () => {
    const warnings: SpecWarning[] = [];
    const p = validateMask(spec({ sizes: [{ id: 'a', width: 170, widht: 171 }], material: { colour: '#000000' } }), (w) => warnings.push(w));
    expect(p.sizes[0]!.width).toBe(170);
    expect(warnings.map((w) => [w.path, w.suggestion])).toEqual([['sizes[0].widht', undefined], ['material.colour', 'color']]);
  });

  it('is the built-in "mask" type', async () => {
    const plugin = await loadItemPlugin('mask');
    expect(plugin.type).toBe('mask');
    expect(plugin.needs(validateMask(spec()))).toEqual({ face: true });
    expect(plugin.sizes(validateMask(spec({ sizes: [{ id: 'S' }, { id: 'M' }] }))).map((s) => s.id)).toEqual(['S', 'M']);
  });
});
