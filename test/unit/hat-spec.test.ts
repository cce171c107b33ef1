/**
 * The hat spec and its size systems. Conversions are checked against the published figures quoted in
 * issue 12 (US 7 1/8 = 22 3/8 in = 56.8 cm; UK one eighth smaller; letter S 54-55, M 56-57, L 58-59,
 * XL 60-61 cm), not against the converter's own formula; every rejection names its JSON path.
 */
import { TryOnError } from '../../src/core/errors.js';
import { validateHat } from '../../src/items/hat/spec.js';
import { formatFitted, mmToLetter, mmToUs, mmToUk, parseFitted, ukToMm, usToMm } from '../../src/items/hat/sizes.js';
import { loadItemPlugin } from '../../src/items/registry.js';
import type { SpecWarning } from '../../src/items/spec-validation.js';

const spec = (extra: Record<string, unknown> = {}) => ({
  type: 'hat', id: 'fedora-1', units: 'mm', sizeSystem: 'us',
  sizes: [{ id: '7', size: '7' }, { id: '7-1-8', size: '7 1/8' }, { id: '7-1-4', size: '7 1/4' }],
  // The default size only with the default sizes (a test that replaces the sizes drops it).
  ...('sizes' in extra ? {} : { defaultSize: '7-1-8' }),
  ...extra,
});

function expectInvalid(input: unknown, path: string): TryOnError {
  let caught: unknown;
  try { validateHat(input); } catch (e) { caught = e; }
  expect(caught).toBeInstanceOf(TryOnError);
  const e = caught as TryOnError;
  expect(e.code).toBe('invalid-spec');
  expect(e.path).toBe(path);
  expect(e.message).toContain(path);
  return e;
}

describe('hat sizes against the published tables', () => {
  it('US 7 1/8 is 22 3/8 in, 56.8 cm (within the tables\' rounding to 1/8 in and 1 mm)', () => {
    const mm = usToMm(7.125);
    expect(Math.abs(mm / 25.4 - (22 + 3 / 8))).toBeLessThan(1 / 16); // the table's inches, to half an eighth
    expect(Math.abs(mm - 568)).toBeLessThan(1.5); // 56.8 cm, printed to the millimetre
  });

  it('a common US chart row by row (6 7/8 = 54.9, 7 = 55.8, 7 1/4 = 57.8, 7 1/2 = 59.8, 7 3/4 = 61.8 cm) within 1 mm', () => {
    // Published US fitted chart (circumference in cm as hat makers print it).
    const chart: [string, number][] = [['6 7/8', 549], ['7', 558], ['7 1/4', 578], ['7 1/2', 598], ['7 3/4', 618]];
    for (const [us, mm] of chart) expect(Math.abs(usToMm(parseFitted(us)!) - mm)).toBeLessThanOrEqual(1);
  });

  it('UK runs one eighth smaller: UK 7 is the head of US 7 1/8', () => {
    expect(ukToMm(7)).toBeCloseTo(usToMm(7.125), 6);
    expect(mmToUk(568)).toBe(7);
    expect(mmToUs(568)).toBe(7.125);
  });

  it('letter sizes hold the whole-centimetre heads the issue lists', () => {
    expect(mmToLetter(540)).toBe('S');
    expect(mmToLetter(552)).toBe('S');
    expect(mmToLetter(560)).toBe('M');
    expect(mmToLetter(574)).toBe('M');
    expect(mmToLetter(585)).toBe('L');
    expect(mmToLetter(610)).toBe('XL');
    expect(mmToLetter(500)).toBeNull();
  });

  it('parses fitted sizes in the ways shops write them, and only eighths', () => {
    expect(parseFitted('7 1/8')).toBe(7.125);
    expect(parseFitted('7-3/8')).toBe(7.375);
    expect(parseFitted('7⅛')).toBe(7.125);
    expect(parseFitted(7.25)).toBe(7.25);
    expect(parseFitted('7.1')).toBeNull();
    expect(parseFitted('seven')).toBeNull();
    expect(formatFitted(7.125)).toBe('7 1/8');
    expect(formatFitted(7.5)).toBe('7 1/2');
    expect(formatFitted(7)).toBe('7');
  });
});

describe('validateHat', () => {
  it('accepts US, UK, letter, cm and mm sizes and resolves them to circumferences and ranges', () => {
    const p = validateHat({
      type: 'hat', id: 'h', sizes: [
        { id: 'us', system: 'us', size: '7 1/8' },
        { id: 'uk', system: 'uk', size: '7' },
        { id: 'm', system: 'letter', size: 'M' },
        { id: 'cm', system: 'cm', size: 58 },
        { id: 'mm', circumference: 590 },
      ],
    });
    const by = Object.fromEntries(p.sizes.map((s) => [s.id, s]));
    expect(by.us!.circumference).toBeCloseTo(568.6, 0);
    expect(by.uk!.circumference).toBeCloseTo(by.us!.circumference, 6);
    expect(by.us!.label).toBe('US 7 1/8');
    expect(by.uk!.label).toBe('UK 7');
    // M covers heads of 56 and 57 cm (to the nearest cm): 555-575 mm, made at 565 mm.
    expect(by.m!.fits).toEqual({ min: 555, max: 575 });
    expect(by.m!.circumference).toBe(565);
    expect(by.cm!.circumference).toBe(580);
    expect(by.mm!.circumference).toBe(590);
    // A fitted size fits half an eighth either way (pi / 16 in = 5 mm).
    expect(by.us!.fits.max - by.us!.fits.min).toBeCloseTo((Math.PI / 8) * 25.4, 6);
    expect(p.hat.shape).toBe('fedora');
    expect(p.hat.referenceSize).toBe('us');
  });

  it('rejects a circumference outside 45-70 cm at its path', () => {
    expectInvalid(spec({ sizes: [{ id: 'a', circumference: 440 }] }), 'sizes[0].circumference');
    expectInvalid(spec({ sizes: [{ id: 'a', circumference: 57 }] }), 'sizes[0].circumference'); // cm written as mm
    expectInvalid(spec({ sizes: [{ id: 'a', size: '7' }, { id: 'b', system: 'cm', size: 72 }] }), 'sizes[1].size');
    expectInvalid(spec({ sizes: [{ id: 'a', size: '5 1/2' }] }), 'sizes[0].size'); // US 5 1/2 = 43.9 cm
    expectInvalid(spec({ fit: { headCircumference: 720 } }), 'fit.headCircumference');
  });

  it('rejects an unknown size system at its path', () => {
    expectInvalid(spec({ sizeSystem: 'eu' }), 'sizeSystem');
    expectInvalid(spec({ sizes: [{ id: 'a', system: 'french', size: 56 }] }), 'sizes[0].system');
    expectInvalid({ type: 'hat', id: 'x', sizes: [{ id: 'a', size: '7' }] }, 'sizes[0].system');
    expectInvalid(spec({ sizes: [{ id: 'a', system: 'letter', size: 'XXXL' }] }), 'sizes[0].size');
    expectInvalid(spec({ sizes: [{ id: 'a', size: '7.1' }] }), 'sizes[0].size');
  });

  it('rejects a brim narrower than the crown at hat.brimWidth, and a brim on a beanie', () => {
    // The crown of a US 7 1/8 (568.6 mm) is 2 x (80.3 + 2) = 164.6 mm across.
    const e = expectInvalid(spec({ hat: { shape: 'fedora', brimWidth: 160 } }), 'hat.brimWidth');
    expect(e.message).toMatch(/narrower than the crown/);
    expect(() => validateHat(spec({ hat: { shape: 'fedora', brimWidth: 170 } }))).not.toThrow();
    expectInvalid(spec({ hat: { shape: 'beanie', brimWidth: 250 } }), 'hat.brimWidth');
  });

  it('rejects other bad fields at their paths', () => {
    expectInvalid(spec({ hat: { shape: 'bowler' } }), 'hat.shape');
    expectInvalid(spec({ hat: { color: 'brown' } }), 'hat.color');
    expectInvalid(spec({ hat: { crownHeight: 5 } }), 'hat.crownHeight');
    expectInvalid(spec({ hat: { referenceSize: 'xl' } }), 'hat.referenceSize');
    expectInvalid(spec({ model: { url: 'a.glb' } }), 'model.units');
    expectInvalid(spec({ model: { url: 'a.glb', units: 'cm', circumference: 5.7 } }), 'model.circumference');
    expectInvalid(spec({ model: { url: 'a.glb', units: 'unknown', circumference: 57 } }), 'model.circumference');
    expect(validateHat(spec({ model: { url: 'a.glb', units: 'cm', circumference: 57 } })).model).toEqual({ url: 'a.glb', units: 'cm', circumference: 57 });
    expectInvalid(spec({ sizes: [{ id: 'a', size: '7', circumference: 570 }] }), 'sizes[0].circumference');
    expectInvalid(spec({ sizes: [{ id: 'a' }] }), 'sizes[0].size');
    expectInvalid(spec({ fit: { aboveEars: 80 } }), 'fit.aboveEars');
  });

  it('warns about unknown fields with the nearest known name', () => {
    const warnings: SpecWarning[] = [];
    validateHat(spec({ hat: { brimWidht: 280 } }), (w) => warnings.push(w));
    expect(warnings.map((w) => [w.path, w.suggestion])).toEqual([['hat.brimWidht', 'brimWidth']]);
  });

  it('grades the default measurements with the reference size', () => {
    const small = validateHat(spec({ sizes: [{ id: 'a', circumference: 540 }] }));
    const large = validateHat(spec({ sizes: [{ id: 'a', circumference: 620 }] }));
    expect(large.hat.brimWidth / small.hat.brimWidth).toBeCloseTo(620 / 540, 6);
  });

  it('is the built-in "hat" type: the registry loads it, it needs the face', async () => {
    const plugin = await loadItemPlugin('hat');
    expect(plugin.type).toBe('hat');
    const p = plugin.validate(spec());
    expect(plugin.needs(p)).toEqual({ face: true });
    expect(plugin.sizes(p).map((s) => s.label)).toEqual(['US 7', 'US 7 1/8', 'US 7 1/4']);
  });
});
