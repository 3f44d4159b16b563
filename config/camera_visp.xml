<?xml version="1.0"?>
<root>
  <!-- The wrist camera of config/camera.yaml in ViSP's vpXmlParserCamera format, as written
       by ViSP's calibration tools. pbvs uses the model without distortion; the second model
       shows how a calibration file with both looks. -->
  <camera>
    <name>pbvs_wrist_camera</name>
    <image_width>640</image_width>
    <image_height>480</image_height>
    <model>
      <type>perspectiveProjWithoutDistortion</type>
      <px>800</px>
      <py>800</py>
      <u0>320</u0>
      <v0>240</v0>
    </model>
    <model>
      <type>perspectiveProjWithDistortion</type>
      <px>798.5</px>
      <py>798.9</py>
      <u0>320.4</u0>
      <v0>239.7</v0>
      <kud>-0.012</kud>
      <kdu>0.012</kdu>
    </model>
  </camera>
</root>
