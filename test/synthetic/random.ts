/**
 * The tests' and benchmarks' seeded generator: mulberry32 (a small 32-bit PRNG) and a standard Gaussian
 * drawn from it (Box-Muller). Test-only: nothing in src/ draws random numbers.
 */

/** Floats in [0, 1) from the 32-bit seed, the same sequence on every platform. */
export function mulberry32(seed: number): () => number {
  let s = seed >>> 0;
  return () => {
    s = (s + 0x6d2b79f5) >>> 0;
    let t = s;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** A standard normal sample from two draws of `rand`. */
export function gaussian(rand: () => number): number {
  const u = Math.max(rand(), 1e-12);
  const v = rand();
  return Math.sqrt(-2 * Math.log(u)) * Math.cos(2 * Math.PI * v);
}
