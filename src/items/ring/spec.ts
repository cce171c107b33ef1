/**
 * The ring product spec. Sizes are given in the shop's ring size system (`sizeSystem`: us, eu, uk, jp);
 * the band is parametric (width, thickness, profile, optional stone) or a glTF with declared units.
 */
import { specValidation, type ProductBase, type SpecWarning } from '../../plugin.js';
import { RING_SIZE_SYSTEMS, innerDiameter, sizeProblem, SYSTEM_INFO, type RingSizeSystem } from './sizes.js';

const { baseProduct, color, invalid, join, numberInRange, object, oneOf, positive, string, withUnknownFieldWarnings } = specValidation;
type Json = specValidation.Json;

export type RingFinger = 'thumb' | 'index' | 'middle' | 'ring' | 'little';
export type RingHand = 'left' | 'right' | 'any';
export type BandProfile = 'flat' | 'comfort' | 'd-shape';

export const RING_FINGERS: readonly RingFinger[] = ['thumb', 'index', 'middle', 'ring', 'little'];
export const BAND_PROFILES: readonly BandProfile[] = ['flat', 'comfort', 'd-shape'];
/** The thinnest band the validator accepts, mm: thinner bands bend out of shape (and render as a line). */
export const MIN_BAND_THICKNESS_MM = 0.5;

export interface RingSize {
  id: string;
  label: string;
  /** The size as written in the product's system (`6.5`, `52`, `M½`). */
  size: number | string;
  /** Inner diameter, mm, from the size system's formula. */
  innerDiameter: number;
}

export interface RingBand {
  /** Width along the finger, mm (default 3). */
  width: number;
  /** Radial thickness of the metal, mm (default 1.6, at least 0.5). */
  thickness: number;
  /** Cross-section: flat (rectangle), comfort (rounded inside and out), d-shape (flat inside, domed outside). */
  profile: BandProfile;
  color: string;
  /** 0 to 1 (default 1: metal). */
  metalness: number;
  /** 0 to 1 (default 0.25). */
  roughness: number;
}

export interface RingStone {
  /** Stone diameter, mm. */
  diameter: number;
  color: string;
  /** Setting: a bezel (a metal collar) or four prongs. */
  setting: 'bezel' | 'prongs';
}

export interface RingModel {
  url: string;
  units: 'm' | 'cm' | 'mm' | 'in';
  /**
   * Inner diameter of the model as modelled, in `units`; each size scales the model so that its inner
   * diameter is the size's. The model's axis (the finger's direction) is its +y, its top (a stone) +z.
   */
  innerDiameter: number;
}

export interface RingFit {
  /**
   * What places the band along the finger. 'webs' (default): against the interdigital webs found on the
   * hand's image (the base of the finger as a ring is worn; `position` while none is found). 'landmarks':
   * at `position` of the MCP-PIP landmark line always (docs/items/ring.md, "Placement").
   */
  anchor: 'webs' | 'landmarks';
  /**
   * Where along the proximal phalanx the band's centre sits, from the MCP (0) to the PIP (1) landmark, with
   * `anchor: 'landmarks'` or while no web is found. Default 0.5: just distal of the finger webs on the
   * labelled photos, which lie at about the middle of the proximal phalanx there (MediaPipe's MCP landmark is
   * the joint's centre, deep in the knuckle). The paper's "MCP end" at 0.3-0.4 sat 0.35-0.42 finger breadths
   * short of hand-labelled ring positions on three photos (docs/items/ring.md).
   */
  position: number;
  /**
   * The fitting inner diameter per unit of the finger's breadth measured in the image (palm or back to the
   * camera). Default 1: a ring whose inner diameter equals the breadth at the ring position.
   */
  diameterPerBreadth: number;
}

export interface RingProduct extends ProductBase {
  type: 'ring';
  sizeSystem: RingSizeSystem;
  sizes: RingSize[];
  finger: RingFinger;
  hand: RingHand;
  band: RingBand;
  stone?: RingStone;
  model?: RingModel;
  fit: RingFit;
  /** Measure the finger (needs the segmentation mask) or not: `auto` (default) or `off`. */
  measure: 'auto' | 'off';
}

export function validateRing(spec: unknown, onWarning?: (warning: SpecWarning) => void): RingProduct {
  return withUnknownFieldWarnings(() => parseRing(spec), onWarning);
}

function parseRing(spec: unknown): RingProduct {
  const { base, sizes, root } = baseProduct(spec, 'ring');
  const sizeSystem = oneOf(root, 'sizeSystem', '', RING_SIZE_SYSTEMS, 'us');
  const parsedSizes = sizes.map((s, i): RingSize => {
    const path = join('sizes', i);
    const v = s.size as number | string;
    if (v === undefined) invalid(join(path, 'size'), `is required (a ${SYSTEM_INFO[sizeSystem].label} ring size)`);
    if (typeof v !== 'number' && typeof v !== 'string') invalid(join(path, 'size'), `expected a ${SYSTEM_INFO[sizeSystem].label} ring size, got ${typeof v}`);
    const problem = sizeProblem(sizeSystem, v);
    if (problem) invalid(join(path, 'size'), problem);
    return {
      id: s.id as string,
      label: s.label === undefined ? `${SYSTEM_INFO[sizeSystem].label} ${String(v)}` : string(s, 'label', path),
      size: v,
      innerDiameter: innerDiameter(sizeSystem, v),
    };
  });
  const bandJson: Json = root.band === undefined ? {} : object(root.band, 'band');
  const band: RingBand = {
    width: numberInRange(bandJson, 'width', 'band', 1, 20, 3),
    thickness: positive(bandJson, 'thickness', 'band', 1.6),
    profile: oneOf(bandJson, 'profile', 'band', BAND_PROFILES, 'comfort'),
    color: color(bandJson, 'color', 'band', '#d4af37'),
    metalness: numberInRange(bandJson, 'metalness', 'band', 0, 1, 1),
    roughness: numberInRange(bandJson, 'roughness', 'band', 0, 1, 0.25),
  };
  if (band.thickness < MIN_BAND_THICKNESS_MM) invalid('band.thickness', `${band.thickness} mm is thinner than ${MIN_BAND_THICKNESS_MM} mm, the thinnest band that holds its shape`);
  if (band.thickness > 6) invalid('band.thickness', `${band.thickness} mm is thicker than 6 mm; check the measurement`);
  let stone: RingStone | undefined;
  if (root.stone !== undefined) {
    const st = object(root.stone, 'stone');
    stone = {
      diameter: numberInRange(st, 'diameter', 'stone', 1, 20, 5),
      color: color(st, 'color', 'stone', '#f2f6ff'),
      setting: oneOf(st, 'setting', 'stone', ['bezel', 'prongs'] as const, 'prongs'),
    };
  }
  let model: RingModel | undefined;
  if (root.model !== undefined) {
    const m = object(root.model, 'model');
    model = {
      url: string(m, 'url', 'model'),
      units: oneOf(m, 'units', 'model', ['m', 'cm', 'mm', 'in'] as const),
      innerDiameter: positive(m, 'innerDiameter', 'model'),
    };
  }
  const fitJson: Json = root.fit === undefined ? {} : object(root.fit, 'fit');
  const fit: RingFit = {
    anchor: oneOf(fitJson, 'anchor', 'fit', ['webs', 'landmarks'] as const, 'webs'),
    position: numberInRange(fitJson, 'position', 'fit', 0, 0.8, 0.5),
    diameterPerBreadth: numberInRange(fitJson, 'diameterPerBreadth', 'fit', 0.8, 1.2, 1),
  };
  const product: RingProduct = {
    ...base, type: 'ring', sizeSystem, sizes: parsedSizes,
    finger: oneOf(root, 'finger', '', RING_FINGERS, 'ring'),
    hand: oneOf(root, 'hand', '', ['left', 'right', 'any'] as const, 'any'),
    band, fit,
    measure: oneOf(root, 'measure', '', ['auto', 'off'] as const, 'auto'),
  };
  if (stone) product.stone = stone;
  if (model) product.model = model;
  return product;
}
