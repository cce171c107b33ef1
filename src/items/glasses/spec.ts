/** The glasses product spec: sizes are the frame measurements printed on a temple, in millimetres. */
import { specValidation, type ProductBase, type SpecWarning } from '../../plugin.js';

const { baseProduct, color, invalid, join, numberInRange, object, oneOf, positive, string, withUnknownFieldWarnings } = specValidation;
type Json = specValidation.Json;

export interface GlassesSize {
  id: string;
  label: string;
  /** Lens (eye) width, mm: the "52" of 52-18-140. */
  lensWidth: number;
  /** Bridge width, mm: the "18". */
  bridgeWidth: number;
  /** Temple (arm) length, mm: the "140". */
  templeLength: number;
  /** Total frame width, hinge to hinge outside, mm. */
  frameWidth: number;
  /** Lens height, mm. */
  lensHeight: number;
}

export type LensShape = 'rectangle' | 'round' | 'aviator';

export interface GlassesFrameStyle {
  shape: LensShape;
  color: string;
  lensColor: string;
  /** 0 (clear) to 1 (opaque). */
  lensOpacity: number;
  /** Rim width around the lens, mm. */
  rimWidth: number;
  /** Frame front thickness, mm. */
  thickness: number;
}

export interface GlassesModel {
  url: string;
  /** Units of the glTF's coordinates. */
  units: 'm' | 'cm' | 'mm' | 'in';
  /** Total frame width of the model, in `units`: each size scales the model to its own frameWidth. */
  referenceWidth: number;
}

export interface GlassesFit {
  /** Distance from the iris (cornea) plane to the lens plane, mm (default 12). */
  vertexDistance: number;
  /** Forward tilt of the frame front, degrees (default 8). */
  pantoscopicTilt: number;
  /** Lens centres above (+) or below (-) the pupils, mm (default 0). */
  verticalOffset: number;
}

export interface GlassesProduct extends ProductBase {
  type: 'glasses';
  sizes: GlassesSize[];
  frame: GlassesFrameStyle;
  model?: GlassesModel;
  fit: GlassesFit;
}

const SHAPES: readonly LensShape[] = ['rectangle', 'round', 'aviator'];

/**
 * Validates a glasses spec. Fields it does not know (a misspelt `templeLenght`) do not reject the spec:
 * each is reported to `onWarning` with its JSON path and the nearest known name.
 */
export function validateGlasses(spec: unknown, onWarning?: (warning: SpecWarning) => void): GlassesProduct {
  return withUnknownFieldWarnings(() => parseGlasses(spec), onWarning);
}

function parseGlasses(spec: unknown): GlassesProduct {
  const { base, sizes, root } = baseProduct(spec, 'glasses');
  const frameJson: Json = root.frame === undefined ? {} : object(root.frame, 'frame');
  const frame: GlassesFrameStyle = {
    shape: oneOf(frameJson, 'shape', 'frame', SHAPES, 'rectangle'),
    color: color(frameJson, 'color', 'frame', '#1b1b1b'),
    lensColor: color(frameJson, 'lensColor', 'frame', '#6b7f8f'),
    lensOpacity: numberInRange(frameJson, 'lensOpacity', 'frame', 0, 1, 0.18),
    rimWidth: positive(frameJson, 'rimWidth', 'frame', 2.6),
    thickness: positive(frameJson, 'thickness', 'frame', 3.5),
  };
  const parsedSizes = sizes.map((s, i): GlassesSize => {
    const path = join('sizes', i);
    const size: GlassesSize = {
      id: s.id as string,
      label: s.label === undefined ? String(s.id) : string(s, 'label', path),
      lensWidth: positive(s, 'lensWidth', path),
      bridgeWidth: positive(s, 'bridgeWidth', path),
      templeLength: positive(s, 'templeLength', path),
      frameWidth: positive(s, 'frameWidth', path),
      lensHeight: positive(s, 'lensHeight', path),
    };
    const front = 2 * size.lensWidth + size.bridgeWidth;
    if (size.frameWidth < front) {
      invalid(join(path, 'frameWidth'), `${size.frameWidth} mm is less than two lenses and the bridge (${front} mm)`);
    }
    if (size.frameWidth > front + 40) {
      invalid(join(path, 'frameWidth'), `${size.frameWidth} mm leaves over 20 mm per side beyond the lenses; check the measurements`);
    }
    return size;
  });
  let model: GlassesModel | undefined;
  if (root.model !== undefined) {
    const m = object(root.model, 'model');
    model = {
      url: string(m, 'url', 'model'),
      units: oneOf(m, 'units', 'model', ['m', 'cm', 'mm', 'in'] as const),
      referenceWidth: positive(m, 'referenceWidth', 'model'),
    };
  }
  const fitJson: Json = root.fit === undefined ? {} : object(root.fit, 'fit');
  const fit: GlassesFit = {
    vertexDistance: numberInRange(fitJson, 'vertexDistance', 'fit', 5, 25, 12),
    pantoscopicTilt: numberInRange(fitJson, 'pantoscopicTilt', 'fit', -5, 20, 8),
    verticalOffset: numberInRange(fitJson, 'verticalOffset', 'fit', -15, 15, 0),
  };
  const product: GlassesProduct = { ...base, type: 'glasses', sizes: parsedSizes, frame, fit };
  if (model) product.model = model;
  return product;
}

/** "52-18-140", the way opticians print a size. */
export function sizeDescription(s: GlassesSize): string {
  return `${s.lensWidth}-${s.bridgeWidth}-${s.templeLength}`;
}
