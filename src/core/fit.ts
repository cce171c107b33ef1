/**
 * Sizes and fit reports: what an item tells the shopper about the size they picked. Ground-floor types,
 * shared by the item contract, the session and the events.
 */

/** A size the shopper can pick, as shown in the size picker. */
export interface SizeOption {
  id: string;
  label: string;
  /** Short human description, for example "52-18-140". */
  description?: string;
}

/**
 * The selected size against the wearer, beyond the measurement's uncertainty. Items sized by a width
 * (glasses) report `narrow` / `wide`; items sized by a circumference (hats, rings, straps) report
 * `small` / `large`.
 */
export type FitVerdict = 'narrow' | 'good' | 'wide' | 'small' | 'large';

/**
 * Fit measurements for the current frame, reported through the `tryon-fit` event. `measures` are in
 * millimetres unless their name says otherwise (an item documents its own keys); the host reports each as
 * the median of the last frames, so a plugin returns its raw per-frame values.
 */
export interface FitReport<M extends string = string> {
  /** The selected size against the wearer (items that size to the body report it). */
  fit?: FitVerdict;
  /** A sentence for the shopper, for example "Fits: 2 mm wider than your face." */
  advice?: string;
  /** The size id to suggest among the product's sizes (the selected one unless it surely does not fit). */
  recommendedSize?: string;
  /** Measured quantities, for example faceWidth, pupillaryDistance, frameWidth. */
  measures: { readonly [K in M]: number };
  /** One-sigma uncertainties of some of the measures, same units. */
  uncertainty?: { readonly [K in M]?: number };
}
