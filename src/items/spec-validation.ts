/**
 * Small validators for product specs. Every failure is a TryOnError('invalid-spec') whose message and
 * `path` name the offending JSON path (for example `sizes[1].lensWidth`), so a merchant can fix the feed.
 */
import { TryOnError } from '../core/errors.js';

export type Json = Record<string, unknown>;

export function invalid(path: string, problem: string): never {
  throw new TryOnError('invalid-spec', `Invalid product spec at ${path || '(root)'}: ${problem}.`, { path });
}

const describe = (v: unknown) => (v === null ? 'null' : Array.isArray(v) ? 'an array' : typeof v === 'string' ? `"${v}"` : typeof v === 'object' ? 'an object' : String(v));

export function object(value: unknown, path: string): Json {
  if (typeof value !== 'object' || value === null || Array.isArray(value)) invalid(path, `expected an object, got ${describe(value)}`);
  return value as Json;
}

export function string(o: Json, key: string, path: string, fallback?: string): string {
  const v = o[key];
  if (v === undefined && fallback !== undefined) return fallback;
  if (typeof v !== 'string' || v.trim() === '') invalid(join(path, key), `expected a non-empty string, got ${describe(v)}`);
  return v;
}

export function optionalString(o: Json, key: string, path: string): string | undefined {
  return o[key] === undefined ? undefined : string(o, key, path);
}

/** A finite number > 0 (a length, in mm unless stated). */
export function positive(o: Json, key: string, path: string, fallback?: number): number {
  const v = o[key];
  if (v === undefined && fallback !== undefined) return fallback;
  if (v === undefined) invalid(join(path, key), 'is required (a length in millimetres)');
  if (typeof v !== 'number' || !Number.isFinite(v) || v <= 0) invalid(join(path, key), `expected a positive number, got ${describe(v)}`);
  return v;
}

export function numberInRange(o: Json, key: string, path: string, min: number, max: number, fallback: number): number {
  const v = o[key];
  if (v === undefined) return fallback;
  if (typeof v !== 'number' || !Number.isFinite(v) || v < min || v > max) invalid(join(path, key), `expected a number from ${min} to ${max}, got ${describe(v)}`);
  return v;
}

export function oneOf<T extends string>(o: Json, key: string, path: string, allowed: readonly T[], fallback?: T): T {
  const v = o[key];
  if (v === undefined && fallback !== undefined) return fallback;
  if (typeof v !== 'string' || !allowed.includes(v as T)) invalid(join(path, key), `expected one of ${allowed.map((a) => `"${a}"`).join(', ')}, got ${describe(v)}`);
  return v as T;
}

/** A CSS-style hex colour, #rgb or #rrggbb. */
export function color(o: Json, key: string, path: string, fallback: string): string {
  const v = o[key];
  if (v === undefined) return fallback;
  if (typeof v !== 'string' || !/^#([0-9a-f]{3}|[0-9a-f]{6})$/i.test(v)) invalid(join(path, key), `expected a hex colour like "#1a1a1a", got ${describe(v)}`);
  return v;
}

export function join(path: string, key: string | number): string {
  if (typeof key === 'number') return `${path}[${key}]`;
  return path ? `${path}.${key}` : key;
}

export interface BaseFields {
  type: string;
  id: string;
  name?: string;
  defaultSize?: string;
}

/**
 * The fields every product shares: `type`, `id`, optional `name`, `units` (must be "mm": sizes are real
 * measurements), `sizes` (a non-empty array of objects with unique string `id`s) and `defaultSize`.
 * Returns the base fields and the raw size objects for the plugin to validate further.
 */
export function baseProduct(spec: unknown, type: string): { base: BaseFields; sizes: Json[]; root: Json } {
  const root = object(spec, '');
  if (root.type !== type) invalid('type', `expected "${type}", got ${describe(root.type)}`);
  const id = string(root, 'id', '');
  const units = root.units ?? 'mm';
  if (units !== 'mm') invalid('units', `sizes must be given in millimetres ("mm"), got ${describe(units)}`);
  if (!Array.isArray(root.sizes) || root.sizes.length === 0) invalid('sizes', 'expected a non-empty array of sizes');
  const seen = new Set<string>();
  const sizes = (root.sizes as unknown[]).map((s, i) => {
    const size = object(s, join('sizes', i));
    const sid = string(size, 'id', join('sizes', i));
    if (seen.has(sid)) invalid(join(join('sizes', i), 'id'), `duplicate size id "${sid}"`);
    seen.add(sid);
    return size;
  });
  const base: BaseFields = { type, id };
  const name = optionalString(root, 'name', '');
  if (name !== undefined) base.name = name;
  const defaultSize = optionalString(root, 'defaultSize', '');
  if (defaultSize !== undefined) {
    if (!seen.has(defaultSize)) invalid('defaultSize', `"${defaultSize}" is not one of the size ids`);
    base.defaultSize = defaultSize;
  }
  return { base, sizes, root };
}
