/**
 * The face mask product spec. A size is the mask's flat width in millimetres (the width of the mask laid flat,
 * which is the arc it spans across the face at the level between nose and mouth when worn), given one of
 * three ways: `width` itself, `faceWidth` (the face breadth the size is made for, converted with
 * WIDTH_PER_FACE_BREADTH), or a standard name (`standard`, or an `id` that is one: child, S, M, L).
 */
import { specValidation, type ProductBase, type SpecWarning } from '../../plugin.js';

const { baseProduct, color, invalid, join, numberInRange, object, oneOf, optionalString, string, withUnknownFieldWarnings } = specValidation;
type Json = specValidation.Json;

export type MaskStandardSize = 'child' | 'S' | 'M' | 'L';

/**
 * Flat widths of the standard sizes, mm. M is the 175 x 95 mm pleated surgical (procedure) mask sold as the
 * one adult size, and child the 145 x 95 mm children's version of it (the common dimensions of both as
 * sold). S and L are this SDK's choice: 15 mm either side of M, the step between child and M halved,
 * so that each size covers a band of face breadths as wide as the adult spread (about +/- 1 SD of ANSUR II
 * bizygomatic breadth, 6 mm, times WIDTH_PER_FACE_BREADTH). A product may give its own widths.
 */
export const STANDARD_MASK_WIDTHS: Readonly<Record<MaskStandardSize, number>> = { child: 145, S: 160, M: 175, L: 190 };

/**
 * The face breadth the SDK measures (faceWidth: the lifted landmarks 234 and 454, the face outline at the
 * ears, across the head) of MediaPipe's canonical (average adult) face, mm.
 */
export const CANONICAL_FACE_BREADTH = 153.2;

/**
 * Mask width that fits per mm of measured face breadth: the M mask (175 mm) fits the average adult face
 * (153.2 mm measured the same way), and the fitting width scales with the face. 175 / 153.2 = 1.142.
 */
export const WIDTH_PER_FACE_BREADTH = STANDARD_MASK_WIDTHS.M / CANONICAL_FACE_BREADTH;

/** Widths a spec may give, mm: narrower than any child's mask or wider than any adult's is a typo. */
export const MASK_WIDTH_RANGE = { min: 100, max: 260 } as const;

export interface MaskSize {
  id: string;
  label: string;
  /** Flat width of the mask, mm. */
  width: number;
  /** How the spec gave it. */
  from: 'width' | 'faceWidth' | 'standard';
}

export type MaskPattern = 'pleated' | 'plain';

export interface MaskMaterial {
  /** Fabric colour (multiplies the texture when there is one). */
  color: string;
  /**
   * URL of an image in the canonical face mesh's UV layout (media face_geometry's
   * canonical_face_model_uv_visualization.png), resolved like every product asset; replaces the pattern.
   */
  texture?: string;
  /** The generated fabric look without a texture: horizontal pleats over a woven grain, or plain weave. */
  pattern: MaskPattern;
  /** 0 (glossy) to 1 (matte cloth). */
  roughness: number;
}

export interface MaskFit {
  /** How far the fabric stands off the skin along the face's normals, mm (default 3). */
  standoff: number;
  /** How far the mask wraps on below and behind the chin and jaw line, mm (default 14). */
  chinWrap: number;
}

export interface MaskProduct extends ProductBase {
  type: 'mask';
  sizes: MaskSize[];
  material: MaskMaterial;
  fit: MaskFit;
}

const STANDARD_NAMES = Object.keys(STANDARD_MASK_WIDTHS) as MaskStandardSize[];

/** A standard size by name, case-insensitive ('m', 'Child'); undefined when the name is none. */
export function standardSize(name: string): MaskStandardSize | undefined {
  return STANDARD_NAMES.find((n) => n.toLowerCase() === name.trim().toLowerCase());
}

/**
 * Validates a mask spec. Unknown fields (a misspelt `widht`) do not reject it: each goes to `onWarning` with
 * its JSON path and the nearest known name.
 */
export function validateMask(spec: unknown, onWarning?: (warning: SpecWarning) => void): MaskProduct {
  return withUnknownFieldWarnings(() => parseMask(spec), onWarning);
}

function parseSize(s: Json, path: string): MaskSize {
  const id = s.id as string;
  const given = (['width', 'faceWidth', 'standard'] as const).filter((k) => s[k] !== undefined);
  if (given.length > 1) invalid(join(path, given[1]!), `give one of width, faceWidth or standard, not both ${given[0]} and ${given[1]}`);
  let width: number;
  let from: MaskSize['from'];
  let defaultLabel = id;
  if (given[0] === 'width') {
    width = numberInRange(s, 'width', path, MASK_WIDTH_RANGE.min, MASK_WIDTH_RANGE.max, NaN);
    from = 'width';
  } else if (given[0] === 'faceWidth') {
    const face = numberInRange(s, 'faceWidth', path, 90, 225, NaN);
    width = Math.round(face * WIDTH_PER_FACE_BREADTH * 10) / 10;
    from = 'faceWidth';
  } else {
    const name: MaskStandardSize | undefined = given[0] === 'standard' ? oneOf(s, 'standard', path, STANDARD_NAMES) : standardSize(id);
    if (name === undefined) {
      return invalid(join(path, 'width'), `is required (the mask's flat width in millimetres), unless the size gives faceWidth or names a standard size (standard: ${STANDARD_NAMES.map((n) => `"${n}"`).join(', ')}, or an id that is one)`);
    }
    width = STANDARD_MASK_WIDTHS[name];
    from = 'standard';
    defaultLabel = name === 'child' ? 'Child' : name;
  }
  return { id, label: s.label === undefined ? defaultLabel : string(s, 'label', path), width, from };
}

function parseMask(spec: unknown): MaskProduct {
  const { base, sizes, root } = baseProduct(spec, 'mask');
  const parsedSizes = sizes.map((s, i) => parseSize(s, join('sizes', i)));
  const m: Json = root.material === undefined ? {} : object(root.material, 'material');
  const material: MaskMaterial = {
    // A texture shows its own colours (white multiplies nothing); the plain fabric defaults to light blue.
    color: color(m, 'color', 'material', m.texture === undefined ? '#8fb3d9' : '#ffffff'),
    pattern: oneOf(m, 'pattern', 'material', ['pleated', 'plain'] as const, 'pleated'),
    roughness: numberInRange(m, 'roughness', 'material', 0, 1, 0.9),
  };
  const texture = optionalString(m, 'texture', 'material');
  if (texture !== undefined) material.texture = texture;
  const f: Json = root.fit === undefined ? {} : object(root.fit, 'fit');
  const fit: MaskFit = {
    standoff: numberInRange(f, 'standoff', 'fit', 1, 10, 3),
    chinWrap: numberInRange(f, 'chinWrap', 'fit', 0, 30, 14),
  };
  return { ...base, type: 'mask', sizes: parsedSizes, material, fit };
}

/** "175 mm wide", with the face breadth it fits. */
export function sizeDescription(s: MaskSize): string {
  return `${s.width} mm wide, fits faces about ${Math.round(s.width / WIDTH_PER_FACE_BREADTH)} mm across`;
}
