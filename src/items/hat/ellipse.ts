/**
 * The sweatband's outline: an ellipse of the size's circumference. Heads are longer than they are broad:
 * the cephalic index (head breadth / head length) of adults is about 0.78-0.80 (ANSUR II means: head
 * breadth about 152 mm, head length about 195 mm), so a hat's opening is an ellipse of that aspect
 * (milliners' "long oval"). Pure.
 */

/** Breadth over length of the sweatband ellipse. */
export const HEAD_ASPECT = 0.8;
/** Thickness of the crown's felt wall, mm (the crown's outside is this far outside the sweatband). */
export const CROWN_WALL = 2;

/** Perimeter of the ellipse with semi-axes a, b: Ramanujan's second approximation (error < 1e-5 relative here). */
export function ellipsePerimeter(a: number, b: number): number {
  const h = ((a - b) / (a + b)) ** 2;
  return Math.PI * (a + b) * (1 + (3 * h) / (10 + Math.sqrt(4 - 3 * h)));
}

/**
 * Semi-axes (mm) of the ellipse of perimeter `circumference` and breadth/length `aspect`: a is half the
 * breadth (x, ear to ear), b half the length (z, front to back).
 */
export function sweatbandEllipse(circumference: number, aspect = HEAD_ASPECT): { a: number; b: number } {
  const b = circumference / ellipsePerimeter(aspect, 1);
  return { a: aspect * b, b };
}
