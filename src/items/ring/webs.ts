/**
 * Where the finger leaves the hand: the interdigital webs beside a finger's proximal phalanx, found on the
 * image. A ring is worn at the base of the finger, its band against the webs; MediaPipe's MCP and PIP
 * landmarks do not say where that is on every hand (on the rendered rigged hand its MCP lies 11-34 px
 * distal of the joint, docs/items/ring.md), the silhouette does.
 *
 * The same cross-sections as the breadth (`sectionReader`: edges perpendicular to the phalanx, each side's
 * search ending just past halfway to the neighbouring finger) are read every image pixel along the
 * MCP-PIP line, from well up the finger down towards the palm. On each side, up the finger (`REFERENCE`
 * of the way from MCP to PIP) the edge is the finger's own: its offset from the centre line and its
 * gradient there are the side's reference. Walking down, the edge curves out into the web and then, past
 * the web's apex, there is skin to the halfway limit and no edge: the web is the last section before
 * `LOST_RUN_PX` consecutive pixels whose edge is missing, fading (under `MIN_GRADIENT_SHARE` of the
 * reference: the silhouette turning into the web's skin) or far out (over `MAX_WIDENING` times the
 * reference offset). The band rests against the more distal of the two webs; where only one side's edge is
 * clear (`CLEAR_EDGE`: a silhouette, not a touching finger's faint line), that side's.
 */
import type { GrayImage, HandState, Intrinsics, Vec2 } from '../../plugin.js';
import { MIN_FACE_ON, fingerSearch } from './fit.js';
import { sectionReader, type BreadthOptions, type Section } from './measure.js';
import { PROXIMAL_PHALANX, type RingPlacement } from './placement.js';
import type { RingFinger } from './spec.js';

/** Fractions of MCP-PIP where the finger's own edges are read for the reference (clear of the webs and the PIP). */
export const REFERENCE: readonly [number, number] = [0.65, 0.9];
/** How far towards the palm the walk goes, as a fraction of MCP-PIP below the MCP landmark. */
const WALK_TO = -0.4;
/**
 * Samples across each section every this many source px (the breadth uses 0.25 for its sub-pixel edges; a
 * web's place along the finger needs no more than a pixel, and the walk reads five times as many sections).
 */
const SAMPLE_STEP = 0.5;
/** Consecutive lost sections (one an image pixel along the finger) that end the finger's edge on a side. */
export const LOST_RUN_PX = 3;
/** An edge weaker than this share of the side's reference gradient is not the finger's. */
export const MIN_GRADIENT_SHARE = 0.5;
/**
 * A side whose reference edge is at least this strong (grey levels per px) is a silhouette against what lies
 * beyond; a weaker one is skin against a touching finger, whose edge fades and reappears before the web.
 */
export const CLEAR_EDGE = 6;
/** An edge further out than this many times the side's reference offset is past the web's apex. */
export const MAX_WIDENING = 1.6;

export interface FingerWebs {
  /** Fraction of the MCP-PIP line (image) at each side's web; null where that side's edge was not followed. */
  left: number | null;
  right: number | null;
  /** The more distal of the sides found: where the band's proximal edge rests. */
  t: number;
  /** The MCP-PIP line's length in the image, source px (to turn mm along the finger into a fraction). */
  lengthPx: number;
}

const median = (v: number[]): number => {
  const s = [...v].sort((a, b) => a - b);
  const m = s.length >> 1;
  return s.length % 2 ? s[m]! : (s[m - 1]! + s[m]!) / 2;
};

/**
 * The webs beside the finger whose proximal phalanx runs from `mcp` to `pip` in the image (source px).
 * Null when neither side's edge can be followed from the reference (the finger off the image, or no clear
 * edge up the finger).
 */
export function findWebs(img: GrayImage, mcp: Vec2, pip: Vec2, o: Omit<BreadthOptions, 'from' | 'to' | 'sections'>): FingerWebs | null {
  const reader = sectionReader(img, mcp, pip, o, SAMPLE_STEP);
  if (!reader) return null;
  // One section a pixel of the image read (a hand crop at half resolution: every 2 source px).
  const dt = Math.max(1, reader.pixelPitch) / reader.lengthPx;
  // Sections from the top of the reference down towards the palm, one a pixel.
  const ts: number[] = [];
  for (let t = REFERENCE[1]; t >= WALK_TO; t -= dt) ts.push(t);
  // Read lazily: each side's walk stops at its web, usually a third to a half of the way down.
  const cache = new Map<number, Section | null>();
  const sectionAt = (i: number): Section | null => {
    if (!cache.has(i)) cache.set(i, reader.at(ts[i]!));
    return cache.get(i)!;
  };
  const side = (key: 'left' | 'right'): { t: number; clear: boolean } | null => {
    const grad = key === 'left' ? 'leftGradient' : 'rightGradient';
    const ref: Section[] = [];
    for (let i = 0; i < ts.length && ts[i]! >= REFERENCE[0]; i++) {
      const s = sectionAt(i);
      if (s && s[key] !== null) ref.push(s);
    }
    if (ref.length < 5) return null;
    const offset = median(ref.map((s) => Math.abs(s[key]!)));
    const gradient = median(ref.map((s) => s[grad]));
    const clear = gradient >= CLEAR_EDGE;
    let last: number | null = null;
    let lost = 0;
    for (let i = 0; i < ts.length; i++) {
      const s = sectionAt(i);
      const e = s?.[key];
      const follows = !!s && e !== null && e !== undefined && Math.abs(e) <= MAX_WIDENING * offset && s[grad] >= MIN_GRADIENT_SHARE * gradient;
      if (follows) {
        last = ts[i]!;
        lost = 0;
      } else if (++lost >= LOST_RUN_PX && last !== null) {
        return { t: last, clear };
      }
    }
    // Followed all the way down: no web within the walk on this side.
    return null;
  };
  const left = side('left');
  const right = side('right');
  const found = [left, right].filter((s): s is { t: number; clear: boolean } => s !== null);
  if (!found.length) return null;
  const clear = found.filter((s) => s.clear);
  return { left: left?.t ?? null, right: right?.t ?? null, t: Math.max(...(clear.length ? clear : found).map((s) => s.t)), lengthPx: reader.lengthPx };
}

/** Where the band's centre may go by the webs, as fractions of MCP-PIP (the spec's `position` range). */
export const WEB_POSITION_RANGE: readonly [number, number] = [0, 0.8];

/**
 * The band's centre by the webs: half the band's width (mm, at the ring's depth) distal of the more distal
 * web, as a fraction of the MCP-PIP landmark line, within `WEB_POSITION_RANGE`. Null without the hand's grey
 * image, with the hand edge-on (`MIN_FACE_ON`: the webs are no silhouette then) or when no web is found.
 * `placement` is any placement of the ring on this hand (its depth sets the px per mm).
 */
export function webPosition(
  frame: { intrinsics: Intrinsics },
  hand: HandState,
  placement: RingPlacement,
  finger: RingFinger,
  bandWidthMm: number,
): { position: number; webs: FingerWebs } | null {
  if (!hand.image || placement.faceOn < MIN_FACE_ON) return null;
  const [iMcp, iPip] = PROXIMAL_PHALANX[finger];
  const { pxPerMm, expectedHalfPx, neighbours } = fingerSearch(frame.intrinsics, hand, placement, finger);
  const webs = findWebs(hand.image, hand.landmarks[iMcp]!, hand.landmarks[iPip]!, { expectedHalfPx, neighbours });
  if (!webs) return null;
  const position = webs.t + (bandWidthMm / 2) * pxPerMm / webs.lengthPx;
  return { position: Math.min(WEB_POSITION_RANGE[1], Math.max(WEB_POSITION_RANGE[0], position)), webs };
}
