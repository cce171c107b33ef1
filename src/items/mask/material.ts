/**
 * The mask's material: a matte cloth MeshStandardMaterial in the spec's colour, over either the spec's
 * texture (an image in the canonical face mesh's UV layout, loaded with three's TextureLoader from the
 * host-resolved URL) or a generated fabric (pleats across the face over a woven grain, a DataTexture in
 * the same UV layout: no image to download, no DOM).
 */
import { Color, DataTexture, DoubleSide, LinearMipmapLinearFilter, MeshStandardMaterial, RGBAFormat, SRGBColorSpace, TextureLoader, type Texture } from 'three';
import { TryOnError } from '../../plugin.js';
import type { MaskMaterial } from './spec.js';

/** Side of the generated fabric texture, texels (over the whole face's UV square: about 0.35 mm each). */
export const FABRIC_TEXELS = 512;
/** Pleat spacing in UV v: about 15 mm on the face (the UV square spans about 175 mm of face height). */
export const PLEAT_PERIOD_V = 0.085;

/** Brightness 0..1 of the generated fabric at texel (x, y) (y = 0 is v = 0, the chin's end). */
export function fabricShade(x: number, y: number, pattern: MaskMaterial['pattern']): number {
  // Woven grain: a two-texel basket weave and a little hashed noise.
  const weave = ((x >> 1) + (y >> 1)) & 1 ? 0.035 : -0.035;
  let h = (x * 374761393 + y * 668265263) | 0;
  h = Math.imul(h ^ (h >>> 13), 1274126177);
  const noise = (((h ^ (h >>> 16)) & 0xff) / 255 - 0.5) * 0.05;
  let pleat = 0;
  if (pattern === 'pleated') {
    // Each pleat: lit at its top fold, shading down to a dark crease under the next fold.
    const phase = ((y / FABRIC_TEXELS) / PLEAT_PERIOD_V) % 1;
    pleat = phase < 0.06 ? -0.28 : 0.06 - 0.2 * phase;
  }
  return Math.min(1, Math.max(0, 0.93 + weave + noise + pleat));
}

/** The generated fabric as a DataTexture (linear brightness, mipmapped). */
export function fabricTexture(pattern: MaskMaterial['pattern']): DataTexture {
  const n = FABRIC_TEXELS;
  const data = new Uint8Array(n * n * 4);
  for (let y = 0; y < n; y++) {
    for (let x = 0; x < n; x++) {
      const v = Math.round(fabricShade(x, y, pattern) * 255);
      const o = (y * n + x) * 4;
      data[o] = v; data[o + 1] = v; data[o + 2] = v; data[o + 3] = 255;
    }
  }
  const texture = new DataTexture(data, n, n, RGBAFormat);
  texture.generateMipmaps = true;
  texture.minFilter = LinearMipmapLinearFilter;
  texture.anisotropy = 4;
  texture.needsUpdate = true;
  return texture;
}

/** Loads the spec's texture (resolved URL), sRGB, v up as the UV layout. */
export async function loadMaskTexture(url: string): Promise<Texture> {
  let texture: Texture;
  try {
    texture = await new TextureLoader().loadAsync(url);
  } catch (cause) {
    throw new TryOnError('asset-load-failed', `Could not load the mask texture ${url} (material.texture). Check the URL and that the server allows it.`, { url, cause });
  }
  texture.colorSpace = SRGBColorSpace;
  texture.anisotropy = 4;
  return texture;
}

export function createMaskMaterial(spec: MaskMaterial, map: Texture): MeshStandardMaterial {
  return new MeshStandardMaterial({
    name: 'tryon-mask-fabric',
    color: new Color(spec.color),
    map,
    roughness: spec.roughness,
    metalness: 0,
    // The inside shows where the wrap strip or a turned head lets it be seen.
    side: DoubleSide,
  });
}
