/** The shadow DOM of <tryon-viewer> (its parts and slots are documented on the element's class) and its overlay texts. */
import type { ViewerStatus } from './attributes.js';
import { VIEWER_STYLES } from '../styles.js';

export const TEMPLATE = `
<style>${VIEWER_STYLES}</style>
<div class="layer" part="layer">
  <video part="video" playsinline muted></video>
  <img class="source" part="image" alt="" crossorigin="anonymous">
  <canvas part="canvas"></canvas>
</div>
<div class="hint" part="hint"><slot name="hint">Look straight at the camera</slot></div>
<div class="calibration" part="calibration"></div>
<div class="overlay starting" part="starting"><slot name="starting">Starting the camera…</slot></div>
<div class="overlay permission" part="permission">
  <slot name="permission">
    <p class="permission-text">The camera is not available. You can try on with a photo instead.</p>
    <button type="button" part="photo-button" class="photo-button">Choose a photo</button>
    <input type="file" accept="image/*,video/*" hidden class="photo-input">
  </slot>
</div>
<div class="overlay error" part="error"><slot name="error"><p class="error-text"></p></slot></div>
<slot></slot>
`;

/** The default permission slot's sentence for a camera that is denied or unavailable (one offer of a photo). */
export function permissionText(status: ViewerStatus): string {
  return status === 'camera-denied'
    ? 'Camera access was denied. Allow the camera in your browser\'s site settings, or try on with a photo instead.'
    : 'The camera is not available: it may be missing, in use by another application, or blocked on this page. You can try on with a photo instead.';
}
