/**
 * Ring size systems against published points: the US formula's own anchors (US 0 = 11.63 mm, US 6 =
 * 16.51 mm, 0.8128 mm per size), the conversion chart of Wikipedia's "Ring size" article (inner diameter,
 * circumference, US / UK / Japan columns: US 1 = 12.45 mm; UK A 37.8, B 39.1, E 42.9, G 45.5, I 48.0 mm
 * circumference; Japan 3 = 13.67 mm), ISO 8653 (EU size = circumference), and Rowlett's dictionary of units
 * (Japan: d = (n + 38) / 3 mm).
 */
import {
  innerCircumference, innerDiameter, indexOfInnerDiameter, nearestSizeLabel, sizeProblem, ukIndex, ukLabel, type RingSizeSystem,
} from '../../src/items/ring/sizes.js';

describe('US / Canada', () => {
  it.each([[0, 11.63], [1, 12.45], [3, 14.07], [6, 16.51], [9, 18.95], [13, 22.20]])('US %p is %p mm inside', (size, mm) => {
    expect(innerDiameter('us', size)).toBeCloseTo(mm, 1);
  });
  it('US 6 is exactly 11.63 + 6 x 0.8128 = 16.5068 mm; quarter sizes read', () => {
    expect(innerDiameter('us', 6)).toBeCloseTo(16.5068, 4);
    expect(innerDiameter('us', '6.25') - innerDiameter('us', 6)).toBeCloseTo(0.2032, 4);
    expect(innerDiameter('us', '6½')).toBeCloseTo(16.9132, 4);
  });
});

describe('EU / ISO 8653', () => {
  it('the size is the inner circumference in mm', () => {
    expect(innerCircumference('eu', 52)).toBeCloseTo(52, 9);
    expect(innerDiameter('eu', 52)).toBeCloseTo(16.55, 2);
    // US 6 (16.51 mm) is EU 51.9: the nearest half size is 52.
    expect(nearestSizeLabel('eu', 16.5068)).toBe('52');
  });
});

describe('UK / Australia letters', () => {
  it.each([['A', 37.8], ['B', 39.1], ['E', 42.9], ['G', 45.5], ['I', 48.0]])('UK %s is %p mm around (Wikipedia chart)', (letter, mm) => {
    expect(Math.abs(innerCircumference('uk', letter) - mm)).toBeLessThan(0.06);
  });
  it('a letter is half a US size (about 1.277 mm of circumference); A is US ½', () => {
    expect(innerCircumference('uk', 'N') - innerCircumference('uk', 'M')).toBeCloseTo(1.2767, 3);
    expect(innerDiameter('uk', 'A')).toBeCloseTo(innerDiameter('us', 0.5), 1);
    expect(innerDiameter('uk', 'M')).toBeCloseTo(innerDiameter('us', 6.5), 1);
  });
  it('reads half letters and Z+n, writes them back', () => {
    expect(ukIndex('M½')).toBe(12.5);
    expect(ukIndex('m 1/2')).toBe(12.5);
    expect(ukIndex('M.5')).toBe(12.5);
    expect(ukIndex('Z+2')).toBe(27);
    expect(ukIndex('AA')).toBeNaN();
    expect(ukLabel(12.5)).toBe('M½');
    expect(ukLabel(27)).toBe('Z+2');
    expect(nearestSizeLabel('uk', innerDiameter('uk', 'Q½'))).toBe('Q½');
  });
});

describe('Japan', () => {
  it('size 1 is 13 mm inner diameter, one third of a mm per size (Rowlett: (n + 38) / 3)', () => {
    expect(innerDiameter('jp', 1)).toBeCloseTo(13, 9);
    for (const n of [1, 5, 9, 13, 20]) expect(innerDiameter('jp', n)).toBeCloseTo((n + 38) / 3, 9);
    expect(innerDiameter('jp', 3)).toBeCloseTo(13.67, 2); // Wikipedia chart
    // JP 9 is about US 5 (15.70 mm).
    expect(Math.abs(innerDiameter('jp', 9) - innerDiameter('us', 5))).toBeLessThan(0.05);
  });
});

describe('conversions and ranges', () => {
  it('every system round-trips diameter and index', () => {
    for (const s of ['us', 'eu', 'uk', 'jp'] as RingSizeSystem[]) {
      for (const d of [14.2, 16.51, 19.3, 21.9]) {
        const i = indexOfInnerDiameter(s, d);
        expect(innerDiameter(s, s === 'uk' ? ukLabel(Math.round(i * 2) / 2) : Math.round(i)) - d).toBeLessThan(1.1);
      }
    }
    expect(nearestSizeLabel('us', 16.51)).toBe('6');
    expect(nearestSizeLabel('us', 16.75)).toBe('6.25');
    expect(nearestSizeLabel('jp', 16.51)).toBe('12');
  });
  it('says why a size is not in its system', () => {
    expect(sizeProblem('us', 6.5)).toBeUndefined();
    expect(sizeProblem('us', 17)).toMatch(/outside the US ring sizes \(0 to 16\)/);
    expect(sizeProblem('us', 6.1)).toMatch(/finest step is 0.25/);
    expect(sizeProblem('eu', 30)).toMatch(/outside the EU/);
    expect(sizeProblem('jp', 6.5)).toMatch(/finest step is 1/);
    expect(sizeProblem('uk', 'M½')).toBeUndefined();
    expect(sizeProblem('uk', 12)).toMatch(/not a UK\/Australia letter size/);
    expect(sizeProblem('uk', 'Z+9')).toMatch(/outside the UK ring sizes \(A to Z\+6\)/);
    expect(sizeProblem('us', 'six')).toMatch(/not a number/);
  });
});
