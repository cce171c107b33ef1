/**
 * <tryon-size-picker for="viewer-id">: buttons for the mounted product's sizes, kept in sync with the
 * viewer through its `tryon-size-change` events, the size the fit advice recommends (`tryon-fit`'s
 * `recommendedSize`) marked. Parts: `list`, `option`, `option selected`, `option recommended`,
 * `recommended-label`.
 */
import type { TryOnViewer } from './viewer.js';

const ElementBase = (globalThis.HTMLElement ?? class {}) as typeof HTMLElement;

const STYLES = `
:host { display: block; }
[part~="list"] { display: flex; flex-wrap: wrap; gap: var(--tryon-picker-gap, 0.5em); margin: 0; padding: 0; list-style: none; }
button {
  font: inherit; cursor: pointer; padding: 0.45em 0.9em; border-radius: var(--tryon-radius, 6px);
  border: 1px solid var(--tryon-picker-border, #bbb); background: var(--tryon-picker-background, #fff); color: inherit;
}
button[aria-pressed="true"] { border-color: var(--tryon-accent-strong, #111); box-shadow: inset 0 0 0 1px var(--tryon-accent-strong, #111); }
small { display: block; opacity: 0.7; font-size: 0.8em; }
button[data-recommended] { border-color: var(--tryon-picker-recommended, #1a7f37); }
[part~="recommended-label"] { display: block; font-size: 0.75em; font-weight: 600; color: var(--tryon-picker-recommended, #1a7f37); }
`;

/**
 * Size buttons for a viewer's mounted product.
 *
 * @tag tryon-size-picker
 * @attr for - id of the <tryon-viewer> to control.
 * @attr product - id of the mounted product whose sizes it shows, when the viewer has several (default: the first mounted).
 * @csspart list - The list of sizes.
 * @csspart option - Each size button.
 * @csspart selected - The selected size's button.
 * @csspart recommended - The recommended size's button (also `data-recommended` on it).
 * @csspart recommended-label - The "Recommended for you" text inside the recommended size's button.
 * @cssprop --tryon-picker-gap - Gap between buttons.
 * @cssprop --tryon-picker-border - Button border colour.
 * @cssprop --tryon-picker-background - Button background.
 * @cssprop --tryon-accent-strong - Border of the selected button.
 * @cssprop --tryon-picker-recommended - Border and label colour of the recommended size.
 */
export class TryOnSizePicker extends ElementBase {
  static get observedAttributes(): string[] {
    return ['for', 'product'];
  }

  /** Text of the recommended size's label (set before the advice arrives, or any time). */
  recommendedText = 'Recommended for you';

  private viewer: TryOnViewer | null = null;
  private readonly list: HTMLUListElement;
  private readonly onChange = (e: Event) => {
    const detail = (e as CustomEvent<{ from: string | null; productId: string }>).detail;
    if (!this.follows(detail?.productId)) return;
    // A new product (first mount): the previous product's recommendation no longer applies.
    if (detail?.from === null) this.recommendedId = null;
    this.renderOptions();
  };
  private recommendedId: string | null = null;
  private readonly onFit = (e: Event) => {
    const detail = (e as CustomEvent<{ recommendedSize?: string; productId: string }>).detail;
    if (!this.follows(detail?.productId)) return;
    const id = detail?.recommendedSize ?? null;
    if (id !== this.recommendedId) {
      this.recommendedId = id;
      this.renderOptions();
    }
  };

  constructor() {
    super();
    const root = this.attachShadow({ mode: 'open' });
    root.innerHTML = `<style>${STYLES}</style><ul part="list" role="group" aria-label="Sizes"></ul>`;
    this.list = root.querySelector('ul')!;
  }

  /** The viewer to control; defaults to the element whose id is the `for` attribute. */
  get for(): string | null { return this.getAttribute('for'); }
  set for(v: string | null) { v === null ? this.removeAttribute('for') : this.setAttribute('for', v); }

  /**
   * The id of the mounted product whose sizes it shows, when the viewer has several (`mount(spec, { add:
   * true })`); without it, the first mounted product.
   */
  get product(): string | null { return this.getAttribute('product'); }
  set product(v: string | null) { v === null ? this.removeAttribute('product') : this.setAttribute('product', v); }

  get target(): TryOnViewer | null { return this.viewer; }
  set target(viewer: TryOnViewer | null) { this.attach(viewer); }

  /** The size id the viewer's latest fit advice recommends (null before any advice). */
  get recommended(): string | null { return this.recommendedId; }

  connectedCallback(): void {
    if (!this.viewer && this.for) this.attach(document.getElementById(this.for) as TryOnViewer | null);
    this.renderOptions();
  }

  disconnectedCallback(): void {
    this.attach(null);
  }

  attributeChangedCallback(): void {
    if (this.isConnected) this.attach(this.for ? (document.getElementById(this.for) as TryOnViewer | null) : null);
  }

  /** Whether an event about `productId` concerns the product shown (the first one without `product`). */
  private follows(productId: string | undefined): boolean {
    const wanted = this.product ?? this.viewer?.product?.id;
    return productId === undefined || wanted === undefined || productId === wanted;
  }

  private attach(viewer: TryOnViewer | null): void {
    this.viewer?.removeEventListener('tryon-size-change', this.onChange);
    this.viewer?.removeEventListener('tryon-fit', this.onFit);
    this.viewer = viewer;
    this.recommendedId = viewer?.fitReportOf(this.product ?? undefined)?.recommendedSize ?? null;
    viewer?.addEventListener('tryon-size-change', this.onChange);
    viewer?.addEventListener('tryon-fit', this.onFit);
    this.renderOptions();
  }

  private renderOptions(): void {
    const viewer = this.viewer;
    this.list.replaceChildren();
    if (!viewer) return;
    const product = this.product ?? undefined;
    const current = viewer.sizeOf(product);
    for (const option of viewer.sizesOf(product)) {
      const li = document.createElement('li');
      const button = document.createElement('button');
      const selected = option.id === current;
      button.type = 'button';
      button.part.add('option');
      if (selected) button.part.add('selected');
      button.setAttribute('aria-pressed', String(selected));
      button.dataset.size = option.id;
      button.textContent = option.label;
      if (option.description) {
        const small = document.createElement('small');
        small.textContent = option.description;
        button.append(small);
      }
      if (option.id === this.recommendedId) {
        button.part.add('recommended');
        button.dataset.recommended = '';
        const label = document.createElement('span');
        label.part.add('recommended-label');
        label.textContent = this.recommendedText;
        button.append(label);
      }
      button.addEventListener('click', () => {
        viewer.setSize(option.id, product).catch(() => undefined);
      });
      li.append(button);
      this.list.append(li);
    }
  }
}
