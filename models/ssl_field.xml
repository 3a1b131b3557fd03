<mujoco model="ssl_field_2015">
  <compiler autolimits="true" angle="degree"/>
  <option timestep="0.00185185" integrator="implicitfast" cone="elliptic" solver="PGS" iterations="20" ls_iterations="10"/>
  <visual>
    <global offwidth="1280" offheight="720"/>
    <headlight ambient="0.5 0.5 0.5"/>
  </visual>
  <default>
    <default class="/"/>
    <default class="yellow0/">
      <default class="yellow0/ssl_robot">
        <default class="yellow0/visual">
          <geom contype="0" conaffinity="0" group="2" density="0"/>
        </default>
        <default class="yellow0/collision">
          <geom condim="3" group="3" friction="0.3 0.005 0.0001" density="0"/>
          <default class="yellow0/hull_ball">
            <geom contype="2" conaffinity="0" priority="1" solref="0.004 1" solimp="0.95 0.99 0.001"/>
          </default>
          <default class="yellow0/hull_robot">
            <geom contype="8" conaffinity="9"/>
          </default>
        </default>
        <default class="yellow0/wheel">
          <site type="box" group="4" size="0.012 0.004 0.027"/>
          <velocity ctrlrange="-8.4 8.4" forcerange="-5.3 5.3" gear="1 0 0 0 0 0" kv="40"/>
        </default>
      </default>
    </default>
    <default class="yellow1/">
      <default class="yellow1/ssl_robot">
        <default class="yellow1/visual">
          <geom contype="0" conaffinity="0" group="2" density="0"/>
        </default>
        <default class="yellow1/collision">
          <geom condim="3" group="3" friction="0.3 0.005 0.0001" density="0"/>
          <default class="yellow1/hull_ball">
            <geom contype="2" conaffinity="0" priority="1" solref="0.004 1" solimp="0.95 0.99 0.001"/>
          </default>
          <default class="yellow1/hull_robot">
            <geom contype="8" conaffinity="9"/>
          </default>
        </default>
        <default class="yellow1/wheel">
          <site type="box" group="4" size="0.012 0.004 0.027"/>
          <velocity ctrlrange="-8.4 8.4" forcerange="-5.3 5.3" gear="1 0 0 0 0 0" kv="40"/>
        </default>
      </default>
    </default>
    <default class="yellow2/">
      <default class="yellow2/ssl_robot">
        <default class="yellow2/visual">
          <geom contype="0" conaffinity="0" group="2" density="0"/>
        </default>
        <default class="yellow2/collision">
          <geom condim="3" group="3" friction="0.3 0.005 0.0001" density="0"/>
          <default class="yellow2/hull_ball">
            <geom contype="2" conaffinity="0" priority="1" solref="0.004 1" solimp="0.95 0.99 0.001"/>
          </default>
          <default class="yellow2/hull_robot">
            <geom contype="8" conaffinity="9"/>
          </default>
        </default>
        <default class="yellow2/wheel">
          <site type="box" group="4" size="0.012 0.004 0.027"/>
          <velocity ctrlrange="-8.4 8.4" forcerange="-5.3 5.3" gear="1 0 0 0 0 0" kv="40"/>
        </default>
      </default>
    </default>
    <default class="yellow3/">
      <default class="yellow3/ssl_robot">
        <default class="yellow3/visual">
          <geom contype="0" conaffinity="0" group="2" density="0"/>
        </default>
        <default class="yellow3/collision">
          <geom condim="3" group="3" friction="0.3 0.005 0.0001" density="0"/>
          <default class="yellow3/hull_ball">
            <geom contype="2" conaffinity="0" priority="1" solref="0.004 1" solimp="0.95 0.99 0.001"/>
          </default>
          <default class="yellow3/hull_robot">
            <geom contype="8" conaffinity="9"/>
          </default>
        </default>
        <default class="yellow3/wheel">
          <site type="box" group="4" size="0.012 0.004 0.027"/>
          <velocity ctrlrange="-8.4 8.4" forcerange="-5.3 5.3" gear="1 0 0 0 0 0" kv="40"/>
        </default>
      </default>
    </default>
    <default class="yellow4/">
      <default class="yellow4/ssl_robot">
        <default class="yellow4/visual">
          <geom contype="0" conaffinity="0" group="2" density="0"/>
        </default>
        <default class="yellow4/collision">
          <geom condim="3" group="3" friction="0.3 0.005 0.0001" density="0"/>
          <default class="yellow4/hull_ball">
            <geom contype="2" conaffinity="0" priority="1" solref="0.004 1" solimp="0.95 0.99 0.001"/>
          </default>
          <default class="yellow4/hull_robot">
            <geom contype="8" conaffinity="9"/>
          </default>
        </default>
        <default class="yellow4/wheel">
          <site type="box" group="4" size="0.012 0.004 0.027"/>
          <velocity ctrlrange="-8.4 8.4" forcerange="-5.3 5.3" gear="1 0 0 0 0 0" kv="40"/>
        </default>
      </default>
    </default>
    <default class="yellow5/">
      <default class="yellow5/ssl_robot">
        <default class="yellow5/visual">
          <geom contype="0" conaffinity="0" group="2" density="0"/>
        </default>
        <default class="yellow5/collision">
          <geom condim="3" group="3" friction="0.3 0.005 0.0001" density="0"/>
          <default class="yellow5/hull_ball">
            <geom contype="2" conaffinity="0" priority="1" solref="0.004 1" solimp="0.95 0.99 0.001"/>
          </default>
          <default class="yellow5/hull_robot">
            <geom contype="8" conaffinity="9"/>
          </default>
        </default>
        <default class="yellow5/wheel">
          <site type="box" group="4" size="0.012 0.004 0.027"/>
          <velocity ctrlrange="-8.4 8.4" forcerange="-5.3 5.3" gear="1 0 0 0 0 0" kv="40"/>
        </default>
      </default>
    </default>
    <default class="blue0/">
      <default class="blue0/ssl_robot">
        <default class="blue0/visual">
          <geom contype="0" conaffinity="0" group="2" density="0"/>
        </default>
        <default class="blue0/collision">
          <geom condim="3" group="3" friction="0.3 0.005 0.0001" density="0"/>
          <default class="blue0/hull_ball">
            <geom contype="2" conaffinity="0" priority="1" solref="0.004 1" solimp="0.95 0.99 0.001"/>
          </default>
          <default class="blue0/hull_robot">
            <geom contype="8" conaffinity="9"/>
          </default>
        </default>
        <default class="blue0/wheel">
          <site type="box" group="4" size="0.012 0.004 0.027"/>
          <velocity ctrlrange="-8.4 8.4" forcerange="-5.3 5.3" gear="1 0 0 0 0 0" kv="40"/>
        </default>
      </default>
    </default>
    <default class="blue1/">
      <default class="blue1/ssl_robot">
        <default class="blue1/visual">
          <geom contype="0" conaffinity="0" group="2" density="0"/>
        </default>
        <default class="blue1/collision">
          <geom condim="3" group="3" friction="0.3 0.005 0.0001" density="0"/>
          <default class="blue1/hull_ball">
            <geom contype="2" conaffinity="0" priority="1" solref="0.004 1" solimp="0.95 0.99 0.001"/>
          </default>
          <default class="blue1/hull_robot">
            <geom contype="8" conaffinity="9"/>
          </default>
        </default>
        <default class="blue1/wheel">
          <site type="box" group="4" size="0.012 0.004 0.027"/>
          <velocity ctrlrange="-8.4 8.4" forcerange="-5.3 5.3" gear="1 0 0 0 0 0" kv="40"/>
        </default>
      </default>
    </default>
    <default class="blue2/">
      <default class="blue2/ssl_robot">
        <default class="blue2/visual">
          <geom contype="0" conaffinity="0" group="2" density="0"/>
        </default>
        <default class="blue2/collision">
          <geom condim="3" group="3" friction="0.3 0.005 0.0001" density="0"/>
          <default class="blue2/hull_ball">
            <geom contype="2" conaffinity="0" priority="1" solref="0.004 1" solimp="0.95 0.99 0.001"/>
          </default>
          <default class="blue2/hull_robot">
            <geom contype="8" conaffinity="9"/>
          </default>
        </default>
        <default class="blue2/wheel">
          <site type="box" group="4" size="0.012 0.004 0.027"/>
          <velocity ctrlrange="-8.4 8.4" forcerange="-5.3 5.3" gear="1 0 0 0 0 0" kv="40"/>
        </default>
      </default>
    </default>
    <default class="blue3/">
      <default class="blue3/ssl_robot">
        <default class="blue3/visual">
          <geom contype="0" conaffinity="0" group="2" density="0"/>
        </default>
        <default class="blue3/collision">
          <geom condim="3" group="3" friction="0.3 0.005 0.0001" density="0"/>
          <default class="blue3/hull_ball">
            <geom contype="2" conaffinity="0" priority="1" solref="0.004 1" solimp="0.95 0.99 0.001"/>
          </default>
          <default class="blue3/hull_robot">
            <geom contype="8" conaffinity="9"/>
          </default>
        </default>
        <default class="blue3/wheel">
          <site type="box" group="4" size="0.012 0.004 0.027"/>
          <velocity ctrlrange="-8.4 8.4" forcerange="-5.3 5.3" gear="1 0 0 0 0 0" kv="40"/>
        </default>
      </default>
    </default>
    <default class="blue4/">
      <default class="blue4/ssl_robot">
        <default class="blue4/visual">
          <geom contype="0" conaffinity="0" group="2" density="0"/>
        </default>
        <default class="blue4/collision">
          <geom condim="3" group="3" friction="0.3 0.005 0.0001" density="0"/>
          <default class="blue4/hull_ball">
            <geom contype="2" conaffinity="0" priority="1" solref="0.004 1" solimp="0.95 0.99 0.001"/>
          </default>
          <default class="blue4/hull_robot">
            <geom contype="8" conaffinity="9"/>
          </default>
        </default>
        <default class="blue4/wheel">
          <site type="box" group="4" size="0.012 0.004 0.027"/>
          <velocity ctrlrange="-8.4 8.4" forcerange="-5.3 5.3" gear="1 0 0 0 0 0" kv="40"/>
        </default>
      </default>
    </default>
    <default class="blue5/">
      <default class="blue5/ssl_robot">
        <default class="blue5/visual">
          <geom contype="0" conaffinity="0" group="2" density="0"/>
        </default>
        <default class="blue5/collision">
          <geom condim="3" group="3" friction="0.3 0.005 0.0001" density="0"/>
          <default class="blue5/hull_ball">
            <geom contype="2" conaffinity="0" priority="1" solref="0.004 1" solimp="0.95 0.99 0.001"/>
          </default>
          <default class="blue5/hull_robot">
            <geom contype="8" conaffinity="9"/>
          </default>
        </default>
        <default class="blue5/wheel">
          <site type="box" group="4" size="0.012 0.004 0.027"/>
          <velocity ctrlrange="-8.4 8.4" forcerange="-5.3 5.3" gear="1 0 0 0 0 0" kv="40"/>
        </default>
      </default>
    </default>
  </default>
  <asset>
    <texture name="carpet" class="/" type="2d" builtin="flat" rgb1="0.16 0.42 0.16" width="64" height="64"/>
    <material name="carpet" class="/" texture="carpet"/>
    <mesh name="yellow0/hull" class="yellow0/" vertex="0.0829 0.035 0.005 0.0745 0.0505 0.005 0.0633 0.064 0.005 0.0496 0.0751 0.005 0.034 0.0833 0.005 0.0172 0.0883 0.005 -0.0003 0.09 0.005 -0.0179 0.0882 0.005 -0.0347 0.083 0.005 -0.0502 0.0747 0.005 -0.0638 0.0635 0.005 -0.0749 0.0499 0.005 -0.0832 0.0344 0.005 -0.0883 0.0175 0.005 -0.09 0 0.005 -0.0883 -0.0175 0.005 -0.0832 -0.0344 0.005 -0.0749 -0.0499 0.005 -0.0638 -0.0635 0.005 -0.0502 -0.0747 0.005 -0.0347 -0.083 0.005 -0.0179 -0.0882 0.005 -0.0003 -0.09 0.005 0.0172 -0.0883 0.005 0.034 -0.0833 0.005 0.0496 -0.0751 0.005 0.0633 -0.064 0.005 0.0745 -0.0505 0.005 0.0829 -0.035 0.005 0.0829 0.035 0.145 0.0745 0.0505 0.145 0.0633 0.064 0.145 0.0496 0.0751 0.145 0.034 0.0833 0.145 0.0172 0.0883 0.145 -0.0003 0.09 0.145 -0.0179 0.0882 0.145 -0.0347 0.083 0.145 -0.0502 0.0747 0.145 -0.0638 0.0635 0.145 -0.0749 0.0499 0.145 -0.0832 0.0344 0.145 -0.0883 0.0175 0.145 -0.09 0 0.145 -0.0883 -0.0175 0.145 -0.0832 -0.0344 0.145 -0.0749 -0.0499 0.145 -0.0638 -0.0635 0.145 -0.0502 -0.0747 0.145 -0.0347 -0.083 0.145 -0.0179 -0.0882 0.145 -0.0003 -0.09 0.145 0.0172 -0.0883 0.145 0.034 -0.0833 0.145 0.0496 -0.0751 0.145 0.0633 -0.064 0.145 0.0745 -0.0505 0.145 0.0829 -0.035 0.145"/>
    <mesh name="yellow1/hull" class="yellow1/" vertex="0.0829 0.035 0.005 0.0745 0.0505 0.005 0.0633 0.064 0.005 0.0496 0.0751 0.005 0.034 0.0833 0.005 0.0172 0.0883 0.005 -0.0003 0.09 0.005 -0.0179 0.0882 0.005 -0.0347 0.083 0.005 -0.0502 0.0747 0.005 -0.0638 0.0635 0.005 -0.0749 0.0499 0.005 -0.0832 0.0344 0.005 -0.0883 0.0175 0.005 -0.09 0 0.005 -0.0883 -0.0175 0.005 -0.0832 -0.0344 0.005 -0.0749 -0.0499 0.005 -0.0638 -0.0635 0.005 -0.0502 -0.0747 0.005 -0.0347 -0.083 0.005 -0.0179 -0.0882 0.005 -0.0003 -0.09 0.005 0.0172 -0.0883 0.005 0.034 -0.0833 0.005 0.0496 -0.0751 0.005 0.0633 -0.064 0.005 0.0745 -0.0505 0.005 0.0829 -0.035 0.005 0.0829 0.035 0.145 0.0745 0.0505 0.145 0.0633 0.064 0.145 0.0496 0.0751 0.145 0.034 0.0833 0.145 0.0172 0.0883 0.145 -0.0003 0.09 0.145 -0.0179 0.0882 0.145 -0.0347 0.083 0.145 -0.0502 0.0747 0.145 -0.0638 0.0635 0.145 -0.0749 0.0499 0.145 -0.0832 0.0344 0.145 -0.0883 0.0175 0.145 -0.09 0 0.145 -0.0883 -0.0175 0.145 -0.0832 -0.0344 0.145 -0.0749 -0.0499 0.145 -0.0638 -0.0635 0.145 -0.0502 -0.0747 0.145 -0.0347 -0.083 0.145 -0.0179 -0.0882 0.145 -0.0003 -0.09 0.145 0.0172 -0.0883 0.145 0.034 -0.0833 0.145 0.0496 -0.0751 0.145 0.0633 -0.064 0.145 0.0745 -0.0505 0.145 0.0829 -0.035 0.145"/>
    <mesh name="yellow2/hull" class="yellow2/" vertex="0.0829 0.035 0.005 0.0745 0.0505 0.005 0.0633 0.064 0.005 0.0496 0.0751 0.005 0.034 0.0833 0.005 0.0172 0.0883 0.005 -0.0003 0.09 0.005 -0.0179 0.0882 0.005 -0.0347 0.083 0.005 -0.0502 0.0747 0.005 -0.0638 0.0635 0.005 -0.0749 0.0499 0.005 -0.0832 0.0344 0.005 -0.0883 0.0175 0.005 -0.09 0 0.005 -0.0883 -0.0175 0.005 -0.0832 -0.0344 0.005 -0.0749 -0.0499 0.005 -0.0638 -0.0635 0.005 -0.0502 -0.0747 0.005 -0.0347 -0.083 0.005 -0.0179 -0.0882 0.005 -0.0003 -0.09 0.005 0.0172 -0.0883 0.005 0.034 -0.0833 0.005 0.0496 -0.0751 0.005 0.0633 -0.064 0.005 0.0745 -0.0505 0.005 0.0829 -0.035 0.005 0.0829 0.035 0.145 0.0745 0.0505 0.145 0.0633 0.064 0.145 0.0496 0.0751 0.145 0.034 0.0833 0.145 0.0172 0.0883 0.145 -0.0003 0.09 0.145 -0.0179 0.0882 0.145 -0.0347 0.083 0.145 -0.0502 0.0747 0.145 -0.0638 0.0635 0.145 -0.0749 0.0499 0.145 -0.0832 0.0344 0.145 -0.0883 0.0175 0.145 -0.09 0 0.145 -0.0883 -0.0175 0.145 -0.0832 -0.0344 0.145 -0.0749 -0.0499 0.145 -0.0638 -0.0635 0.145 -0.0502 -0.0747 0.145 -0.0347 -0.083 0.145 -0.0179 -0.0882 0.145 -0.0003 -0.09 0.145 0.0172 -0.0883 0.145 0.034 -0.0833 0.145 0.0496 -0.0751 0.145 0.0633 -0.064 0.145 0.0745 -0.0505 0.145 0.0829 -0.035 0.145"/>
    <mesh name="yellow3/hull" class="yellow3/" vertex="0.0829 0.035 0.005 0.0745 0.0505 0.005 0.0633 0.064 0.005 0.0496 0.0751 0.005 0.034 0.0833 0.005 0.0172 0.0883 0.005 -0.0003 0.09 0.005 -0.0179 0.0882 0.005 -0.0347 0.083 0.005 -0.0502 0.0747 0.005 -0.0638 0.0635 0.005 -0.0749 0.0499 0.005 -0.0832 0.0344 0.005 -0.0883 0.0175 0.005 -0.09 0 0.005 -0.0883 -0.0175 0.005 -0.0832 -0.0344 0.005 -0.0749 -0.0499 0.005 -0.0638 -0.0635 0.005 -0.0502 -0.0747 0.005 -0.0347 -0.083 0.005 -0.0179 -0.0882 0.005 -0.0003 -0.09 0.005 0.0172 -0.0883 0.005 0.034 -0.0833 0.005 0.0496 -0.0751 0.005 0.0633 -0.064 0.005 0.0745 -0.0505 0.005 0.0829 -0.035 0.005 0.0829 0.035 0.145 0.0745 0.0505 0.145 0.0633 0.064 0.145 0.0496 0.0751 0.145 0.034 0.0833 0.145 0.0172 0.0883 0.145 -0.0003 0.09 0.145 -0.0179 0.0882 0.145 -0.0347 0.083 0.145 -0.0502 0.0747 0.145 -0.0638 0.0635 0.145 -0.0749 0.0499 0.145 -0.0832 0.0344 0.145 -0.0883 0.0175 0.145 -0.09 0 0.145 -0.0883 -0.0175 0.145 -0.0832 -0.0344 0.145 -0.0749 -0.0499 0.145 -0.0638 -0.0635 0.145 -0.0502 -0.0747 0.145 -0.0347 -0.083 0.145 -0.0179 -0.0882 0.145 -0.0003 -0.09 0.145 0.0172 -0.0883 0.145 0.034 -0.0833 0.145 0.0496 -0.0751 0.145 0.0633 -0.064 0.145 0.0745 -0.0505 0.145 0.0829 -0.035 0.145"/>
    <mesh name="yellow4/hull" class="yellow4/" vertex="0.0829 0.035 0.005 0.0745 0.0505 0.005 0.0633 0.064 0.005 0.0496 0.0751 0.005 0.034 0.0833 0.005 0.0172 0.0883 0.005 -0.0003 0.09 0.005 -0.0179 0.0882 0.005 -0.0347 0.083 0.005 -0.0502 0.0747 0.005 -0.0638 0.0635 0.005 -0.0749 0.0499 0.005 -0.0832 0.0344 0.005 -0.0883 0.0175 0.005 -0.09 0 0.005 -0.0883 -0.0175 0.005 -0.0832 -0.0344 0.005 -0.0749 -0.0499 0.005 -0.0638 -0.0635 0.005 -0.0502 -0.0747 0.005 -0.0347 -0.083 0.005 -0.0179 -0.0882 0.005 -0.0003 -0.09 0.005 0.0172 -0.0883 0.005 0.034 -0.0833 0.005 0.0496 -0.0751 0.005 0.0633 -0.064 0.005 0.0745 -0.0505 0.005 0.0829 -0.035 0.005 0.0829 0.035 0.145 0.0745 0.0505 0.145 0.0633 0.064 0.145 0.0496 0.0751 0.145 0.034 0.0833 0.145 0.0172 0.0883 0.145 -0.0003 0.09 0.145 -0.0179 0.0882 0.145 -0.0347 0.083 0.145 -0.0502 0.0747 0.145 -0.0638 0.0635 0.145 -0.0749 0.0499 0.145 -0.0832 0.0344 0.145 -0.0883 0.0175 0.145 -0.09 0 0.145 -0.0883 -0.0175 0.145 -0.0832 -0.0344 0.145 -0.0749 -0.0499 0.145 -0.0638 -0.0635 0.145 -0.0502 -0.0747 0.145 -0.0347 -0.083 0.145 -0.0179 -0.0882 0.145 -0.0003 -0.09 0.145 0.0172 -0.0883 0.145 0.034 -0.0833 0.145 0.0496 -0.0751 0.145 0.0633 -0.064 0.145 0.0745 -0.0505 0.145 0.0829 -0.035 0.145"/>
    <mesh name="yellow5/hull" class="yellow5/" vertex="0.0829 0.035 0.005 0.0745 0.0505 0.005 0.0633 0.064 0.005 0.0496 0.0751 0.005 0.034 0.0833 0.005 0.0172 0.0883 0.005 -0.0003 0.09 0.005 -0.0179 0.0882 0.005 -0.0347 0.083 0.005 -0.0502 0.0747 0.005 -0.0638 0.0635 0.005 -0.0749 0.0499 0.005 -0.0832 0.0344 0.005 -0.0883 0.0175 0.005 -0.09 0 0.005 -0.0883 -0.0175 0.005 -0.0832 -0.0344 0.005 -0.0749 -0.0499 0.005 -0.0638 -0.0635 0.005 -0.0502 -0.0747 0.005 -0.0347 -0.083 0.005 -0.0179 -0.0882 0.005 -0.0003 -0.09 0.005 0.0172 -0.0883 0.005 0.034 -0.0833 0.005 0.0496 -0.0751 0.005 0.0633 -0.064 0.005 0.0745 -0.0505 0.005 0.0829 -0.035 0.005 0.0829 0.035 0.145 0.0745 0.0505 0.145 0.0633 0.064 0.145 0.0496 0.0751 0.145 0.034 0.0833 0.145 0.0172 0.0883 0.145 -0.0003 0.09 0.145 -0.0179 0.0882 0.145 -0.0347 0.083 0.145 -0.0502 0.0747 0.145 -0.0638 0.0635 0.145 -0.0749 0.0499 0.145 -0.0832 0.0344 0.145 -0.0883 0.0175 0.145 -0.09 0 0.145 -0.0883 -0.0175 0.145 -0.0832 -0.0344 0.145 -0.0749 -0.0499 0.145 -0.0638 -0.0635 0.145 -0.0502 -0.0747 0.145 -0.0347 -0.083 0.145 -0.0179 -0.0882 0.145 -0.0003 -0.09 0.145 0.0172 -0.0883 0.145 0.034 -0.0833 0.145 0.0496 -0.0751 0.145 0.0633 -0.064 0.145 0.0745 -0.0505 0.145 0.0829 -0.035 0.145"/>
    <mesh name="blue0/hull" class="blue0/" vertex="0.0829 0.035 0.005 0.0745 0.0505 0.005 0.0633 0.064 0.005 0.0496 0.0751 0.005 0.034 0.0833 0.005 0.0172 0.0883 0.005 -0.0003 0.09 0.005 -0.0179 0.0882 0.005 -0.0347 0.083 0.005 -0.0502 0.0747 0.005 -0.0638 0.0635 0.005 -0.0749 0.0499 0.005 -0.0832 0.0344 0.005 -0.0883 0.0175 0.005 -0.09 0 0.005 -0.0883 -0.0175 0.005 -0.0832 -0.0344 0.005 -0.0749 -0.0499 0.005 -0.0638 -0.0635 0.005 -0.0502 -0.0747 0.005 -0.0347 -0.083 0.005 -0.0179 -0.0882 0.005 -0.0003 -0.09 0.005 0.0172 -0.0883 0.005 0.034 -0.0833 0.005 0.0496 -0.0751 0.005 0.0633 -0.064 0.005 0.0745 -0.0505 0.005 0.0829 -0.035 0.005 0.0829 0.035 0.145 0.0745 0.0505 0.145 0.0633 0.064 0.145 0.0496 0.0751 0.145 0.034 0.0833 0.145 0.0172 0.0883 0.145 -0.0003 0.09 0.145 -0.0179 0.0882 0.145 -0.0347 0.083 0.145 -0.0502 0.0747 0.145 -0.0638 0.0635 0.145 -0.0749 0.0499 0.145 -0.0832 0.0344 0.145 -0.0883 0.0175 0.145 -0.09 0 0.145 -0.0883 -0.0175 0.145 -0.0832 -0.0344 0.145 -0.0749 -0.0499 0.145 -0.0638 -0.0635 0.145 -0.0502 -0.0747 0.145 -0.0347 -0.083 0.145 -0.0179 -0.0882 0.145 -0.0003 -0.09 0.145 0.0172 -0.0883 0.145 0.034 -0.0833 0.145 0.0496 -0.0751 0.145 0.0633 -0.064 0.145 0.0745 -0.0505 0.145 0.0829 -0.035 0.145"/>
    <mesh name="blue1/hull" class="blue1/" vertex="0.0829 0.035 0.005 0.0745 0.0505 0.005 0.0633 0.064 0.005 0.0496 0.0751 0.005 0.034 0.0833 0.005 0.0172 0.0883 0.005 -0.0003 0.09 0.005 -0.0179 0.0882 0.005 -0.0347 0.083 0.005 -0.0502 0.0747 0.005 -0.0638 0.0635 0.005 -0.0749 0.0499 0.005 -0.0832 0.0344 0.005 -0.0883 0.0175 0.005 -0.09 0 0.005 -0.0883 -0.0175 0.005 -0.0832 -0.0344 0.005 -0.0749 -0.0499 0.005 -0.0638 -0.0635 0.005 -0.0502 -0.0747 0.005 -0.0347 -0.083 0.005 -0.0179 -0.0882 0.005 -0.0003 -0.09 0.005 0.0172 -0.0883 0.005 0.034 -0.0833 0.005 0.0496 -0.0751 0.005 0.0633 -0.064 0.005 0.0745 -0.0505 0.005 0.0829 -0.035 0.005 0.0829 0.035 0.145 0.0745 0.0505 0.145 0.0633 0.064 0.145 0.0496 0.0751 0.145 0.034 0.0833 0.145 0.0172 0.0883 0.145 -0.0003 0.09 0.145 -0.0179 0.0882 0.145 -0.0347 0.083 0.145 -0.0502 0.0747 0.145 -0.0638 0.0635 0.145 -0.0749 0.0499 0.145 -0.0832 0.0344 0.145 -0.0883 0.0175 0.145 -0.09 0 0.145 -0.0883 -0.0175 0.145 -0.0832 -0.0344 0.145 -0.0749 -0.0499 0.145 -0.0638 -0.0635 0.145 -0.0502 -0.0747 0.145 -0.0347 -0.083 0.145 -0.0179 -0.0882 0.145 -0.0003 -0.09 0.145 0.0172 -0.0883 0.145 0.034 -0.0833 0.145 0.0496 -0.0751 0.145 0.0633 -0.064 0.145 0.0745 -0.0505 0.145 0.0829 -0.035 0.145"/>
    <mesh name="blue2/hull" class="blue2/" vertex="0.0829 0.035 0.005 0.0745 0.0505 0.005 0.0633 0.064 0.005 0.0496 0.0751 0.005 0.034 0.0833 0.005 0.0172 0.0883 0.005 -0.0003 0.09 0.005 -0.0179 0.0882 0.005 -0.0347 0.083 0.005 -0.0502 0.0747 0.005 -0.0638 0.0635 0.005 -0.0749 0.0499 0.005 -0.0832 0.0344 0.005 -0.0883 0.0175 0.005 -0.09 0 0.005 -0.0883 -0.0175 0.005 -0.0832 -0.0344 0.005 -0.0749 -0.0499 0.005 -0.0638 -0.0635 0.005 -0.0502 -0.0747 0.005 -0.0347 -0.083 0.005 -0.0179 -0.0882 0.005 -0.0003 -0.09 0.005 0.0172 -0.0883 0.005 0.034 -0.0833 0.005 0.0496 -0.0751 0.005 0.0633 -0.064 0.005 0.0745 -0.0505 0.005 0.0829 -0.035 0.005 0.0829 0.035 0.145 0.0745 0.0505 0.145 0.0633 0.064 0.145 0.0496 0.0751 0.145 0.034 0.0833 0.145 0.0172 0.0883 0.145 -0.0003 0.09 0.145 -0.0179 0.0882 0.145 -0.0347 0.083 0.145 -0.0502 0.0747 0.145 -0.0638 0.0635 0.145 -0.0749 0.0499 0.145 -0.0832 0.0344 0.145 -0.0883 0.0175 0.145 -0.09 0 0.145 -0.0883 -0.0175 0.145 -0.0832 -0.0344 0.145 -0.0749 -0.0499 0.145 -0.0638 -0.0635 0.145 -0.0502 -0.0747 0.145 -0.0347 -0.083 0.145 -0.0179 -0.0882 0.145 -0.0003 -0.09 0.145 0.0172 -0.0883 0.145 0.034 -0.0833 0.145 0.0496 -0.0751 0.145 0.0633 -0.064 0.145 0.0745 -0.0505 0.145 0.0829 -0.035 0.145"/>
    <mesh name="blue3/hull" class="blue3/" vertex="0.0829 0.035 0.005 0.0745 0.0505 0.005 0.0633 0.064 0.005 0.0496 0.0751 0.005 0.034 0.0833 0.005 0.0172 0.0883 0.005 -0.0003 0.09 0.005 -0.0179 0.0882 0.005 -0.0347 0.083 0.005 -0.0502 0.0747 0.005 -0.0638 0.0635 0.005 -0.0749 0.0499 0.005 -0.0832 0.0344 0.005 -0.0883 0.0175 0.005 -0.09 0 0.005 -0.0883 -0.0175 0.005 -0.0832 -0.0344 0.005 -0.0749 -0.0499 0.005 -0.0638 -0.0635 0.005 -0.0502 -0.0747 0.005 -0.0347 -0.083 0.005 -0.0179 -0.0882 0.005 -0.0003 -0.09 0.005 0.0172 -0.0883 0.005 0.034 -0.0833 0.005 0.0496 -0.0751 0.005 0.0633 -0.064 0.005 0.0745 -0.0505 0.005 0.0829 -0.035 0.005 0.0829 0.035 0.145 0.0745 0.0505 0.145 0.0633 0.064 0.145 0.0496 0.0751 0.145 0.034 0.0833 0.145 0.0172 0.0883 0.145 -0.0003 0.09 0.145 -0.0179 0.0882 0.145 -0.0347 0.083 0.145 -0.0502 0.0747 0.145 -0.0638 0.0635 0.145 -0.0749 0.0499 0.145 -0.0832 0.0344 0.145 -0.0883 0.0175 0.145 -0.09 0 0.145 -0.0883 -0.0175 0.145 -0.0832 -0.0344 0.145 -0.0749 -0.0499 0.145 -0.0638 -0.0635 0.145 -0.0502 -0.0747 0.145 -0.0347 -0.083 0.145 -0.0179 -0.0882 0.145 -0.0003 -0.09 0.145 0.0172 -0.0883 0.145 0.034 -0.0833 0.145 0.0496 -0.0751 0.145 0.0633 -0.064 0.145 0.0745 -0.0505 0.145 0.0829 -0.035 0.145"/>
    <mesh name="blue4/hull" class="blue4/" vertex="0.0829 0.035 0.005 0.0745 0.0505 0.005 0.0633 0.064 0.005 0.0496 0.0751 0.005 0.034 0.0833 0.005 0.0172 0.0883 0.005 -0.0003 0.09 0.005 -0.0179 0.0882 0.005 -0.0347 0.083 0.005 -0.0502 0.0747 0.005 -0.0638 0.0635 0.005 -0.0749 0.0499 0.005 -0.0832 0.0344 0.005 -0.0883 0.0175 0.005 -0.09 0 0.005 -0.0883 -0.0175 0.005 -0.0832 -0.0344 0.005 -0.0749 -0.0499 0.005 -0.0638 -0.0635 0.005 -0.0502 -0.0747 0.005 -0.0347 -0.083 0.005 -0.0179 -0.0882 0.005 -0.0003 -0.09 0.005 0.0172 -0.0883 0.005 0.034 -0.0833 0.005 0.0496 -0.0751 0.005 0.0633 -0.064 0.005 0.0745 -0.0505 0.005 0.0829 -0.035 0.005 0.0829 0.035 0.145 0.0745 0.0505 0.145 0.0633 0.064 0.145 0.0496 0.0751 0.145 0.034 0.0833 0.145 0.0172 0.0883 0.145 -0.0003 0.09 0.145 -0.0179 0.0882 0.145 -0.0347 0.083 0.145 -0.0502 0.0747 0.145 -0.0638 0.0635 0.145 -0.0749 0.0499 0.145 -0.0832 0.0344 0.145 -0.0883 0.0175 0.145 -0.09 0 0.145 -0.0883 -0.0175 0.145 -0.0832 -0.0344 0.145 -0.0749 -0.0499 0.145 -0.0638 -0.0635 0.145 -0.0502 -0.0747 0.145 -0.0347 -0.083 0.145 -0.0179 -0.0882 0.145 -0.0003 -0.09 0.145 0.0172 -0.0883 0.145 0.034 -0.0833 0.145 0.0496 -0.0751 0.145 0.0633 -0.064 0.145 0.0745 -0.0505 0.145 0.0829 -0.035 0.145"/>
    <mesh name="blue5/hull" class="blue5/" vertex="0.0829 0.035 0.005 0.0745 0.0505 0.005 0.0633 0.064 0.005 0.0496 0.0751 0.005 0.034 0.0833 0.005 0.0172 0.0883 0.005 -0.0003 0.09 0.005 -0.0179 0.0882 0.005 -0.0347 0.083 0.005 -0.0502 0.0747 0.005 -0.0638 0.0635 0.005 -0.0749 0.0499 0.005 -0.0832 0.0344 0.005 -0.0883 0.0175 0.005 -0.09 0 0.005 -0.0883 -0.0175 0.005 -0.0832 -0.0344 0.005 -0.0749 -0.0499 0.005 -0.0638 -0.0635 0.005 -0.0502 -0.0747 0.005 -0.0347 -0.083 0.005 -0.0179 -0.0882 0.005 -0.0003 -0.09 0.005 0.0172 -0.0883 0.005 0.034 -0.0833 0.005 0.0496 -0.0751 0.005 0.0633 -0.064 0.005 0.0745 -0.0505 0.005 0.0829 -0.035 0.005 0.0829 0.035 0.145 0.0745 0.0505 0.145 0.0633 0.064 0.145 0.0496 0.0751 0.145 0.034 0.0833 0.145 0.0172 0.0883 0.145 -0.0003 0.09 0.145 -0.0179 0.0882 0.145 -0.0347 0.083 0.145 -0.0502 0.0747 0.145 -0.0638 0.0635 0.145 -0.0749 0.0499 0.145 -0.0832 0.0344 0.145 -0.0883 0.0175 0.145 -0.09 0 0.145 -0.0883 -0.0175 0.145 -0.0832 -0.0344 0.145 -0.0749 -0.0499 0.145 -0.0638 -0.0635 0.145 -0.0502 -0.0747 0.145 -0.0347 -0.083 0.145 -0.0179 -0.0882 0.145 -0.0003 -0.09 0.145 0.0172 -0.0883 0.145 0.034 -0.0833 0.145 0.0496 -0.0751 0.145 0.0633 -0.064 0.145 0.0745 -0.0505 0.145 0.0829 -0.035 0.145"/>
  </asset>
  <worldbody>
    <light name="sun" class="/" directional="true" pos="0 0 6" dir="0 0 -1"/>
    <camera name="overview" class="/" pos="0 -7.5 7" xyaxes="1 0 0 0 0.68 0.73"/>
    <geom name="floor" class="/" type="plane" contype="0" conaffinity="0" group="0" size="5.2 3.7 0.05" material="carpet"/>
    <site name="line_boundary0" class="/" type="box" group="2" pos="0 -3 0.0005" euler="0 0 0" size="4.505 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_boundary1" class="/" type="box" group="2" pos="4.5 0 0.0005" euler="0 0 90" size="3.005 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_boundary2" class="/" type="box" group="2" pos="0 3 0.0005" euler="0 0 180" size="4.505 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_boundary3" class="/" type="box" group="2" pos="-4.5 0 0.0005" euler="0 0 -90" size="3.005 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_half" class="/" type="box" group="2" pos="0 0 0.0005" euler="0 0 90" size="3.005 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_centre0" class="/" type="box" group="2" pos="0.491481 0.0647048 0.0005" euler="0 0 97.5" size="0.0702631 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_centre1" class="/" type="box" group="2" pos="0.457988 0.189705 0.0005" euler="0 0 112.5" size="0.0702631 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_centre2" class="/" type="box" group="2" pos="0.393283 0.301777 0.0005" euler="0 0 127.5" size="0.0702631 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_centre3" class="/" type="box" group="2" pos="0.301777 0.393283 0.0005" euler="0 0 142.5" size="0.0702631 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_centre4" class="/" type="box" group="2" pos="0.189705 0.457988 0.0005" euler="0 0 157.5" size="0.0702631 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_centre5" class="/" type="box" group="2" pos="0.0647048 0.491481 0.0005" euler="0 0 172.5" size="0.0702631 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_centre6" class="/" type="box" group="2" pos="-0.0647048 0.491481 0.0005" euler="0 0 -172.5" size="0.0702631 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_centre7" class="/" type="box" group="2" pos="-0.189705 0.457988 0.0005" euler="0 0 -157.5" size="0.0702631 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_centre8" class="/" type="box" group="2" pos="-0.301777 0.393283 0.0005" euler="0 0 -142.5" size="0.0702631 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_centre9" class="/" type="box" group="2" pos="-0.393283 0.301777 0.0005" euler="0 0 -127.5" size="0.0702631 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_centre10" class="/" type="box" group="2" pos="-0.457988 0.189705 0.0005" euler="0 0 -112.5" size="0.0702631 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_centre11" class="/" type="box" group="2" pos="-0.491481 0.0647048 0.0005" euler="0 0 -97.5" size="0.0702631 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_centre12" class="/" type="box" group="2" pos="-0.491481 -0.0647048 0.0005" euler="0 0 -82.5" size="0.0702631 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_centre13" class="/" type="box" group="2" pos="-0.457988 -0.189705 0.0005" euler="0 0 -67.5" size="0.0702631 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_centre14" class="/" type="box" group="2" pos="-0.393283 -0.301777 0.0005" euler="0 0 -52.5" size="0.0702631 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_centre15" class="/" type="box" group="2" pos="-0.301777 -0.393283 0.0005" euler="0 0 -37.5" size="0.0702631 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_centre16" class="/" type="box" group="2" pos="-0.189705 -0.457988 0.0005" euler="0 0 -22.5" size="0.0702631 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_centre17" class="/" type="box" group="2" pos="-0.0647048 -0.491481 0.0005" euler="0 0 -7.5" size="0.0702631 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_centre18" class="/" type="box" group="2" pos="0.0647048 -0.491481 0.0005" euler="0 0 7.5" size="0.0702631 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_centre19" class="/" type="box" group="2" pos="0.189705 -0.457988 0.0005" euler="0 0 22.5" size="0.0702631 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_centre20" class="/" type="box" group="2" pos="0.301777 -0.393283 0.0005" euler="0 0 37.5" size="0.0702631 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_centre21" class="/" type="box" group="2" pos="0.393283 -0.301777 0.0005" euler="0 0 52.5" size="0.0702631 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_centre22" class="/" type="box" group="2" pos="0.457988 -0.189705 0.0005" euler="0 0 67.5" size="0.0702631 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_centre23" class="/" type="box" group="2" pos="0.491481 -0.0647048 0.0005" euler="0 0 82.5" size="0.0702631 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_right0" class="/" type="box" group="2" pos="4.40245 1.24039 0.0005" euler="0 0 -174.375" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_right1" class="/" type="box" group="2" pos="4.21111 1.20233 0.0005" euler="0 0 -163.125" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_right2" class="/" type="box" group="2" pos="4.03087 1.12767 0.0005" euler="0 0 -151.875" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_right3" class="/" type="box" group="2" pos="3.86866 1.01929 0.0005" euler="0 0 -140.625" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_right4" class="/" type="box" group="2" pos="3.73071 0.881339 0.0005" euler="0 0 -129.375" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_right5" class="/" type="box" group="2" pos="3.62233 0.719127 0.0005" euler="0 0 -118.125" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_right6" class="/" type="box" group="2" pos="3.54767 0.538887 0.0005" euler="0 0 -106.875" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_right7" class="/" type="box" group="2" pos="3.50961 0.347545 0.0005" euler="0 0 -95.625" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_right8" class="/" type="box" group="2" pos="3.5 0 0.0005" euler="0 0 -90" size="0.255 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_right9" class="/" type="box" group="2" pos="3.50961 -0.347545 0.0005" euler="0 0 -84.375" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_right10" class="/" type="box" group="2" pos="3.54767 -0.538887 0.0005" euler="0 0 -73.125" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_right11" class="/" type="box" group="2" pos="3.62233 -0.719127 0.0005" euler="0 0 -61.875" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_right12" class="/" type="box" group="2" pos="3.73071 -0.881339 0.0005" euler="0 0 -50.625" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_right13" class="/" type="box" group="2" pos="3.86866 -1.01929 0.0005" euler="0 0 -39.375" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_right14" class="/" type="box" group="2" pos="4.03087 -1.12767 0.0005" euler="0 0 -28.125" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_right15" class="/" type="box" group="2" pos="4.21111 -1.20233 0.0005" euler="0 0 -16.875" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_right16" class="/" type="box" group="2" pos="4.40245 -1.24039 0.0005" euler="0 0 -5.625" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_left0" class="/" type="box" group="2" pos="-4.40245 1.24039 0.0005" euler="0 0 -5.625" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_left1" class="/" type="box" group="2" pos="-4.21111 1.20233 0.0005" euler="0 0 -16.875" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_left2" class="/" type="box" group="2" pos="-4.03087 1.12767 0.0005" euler="0 0 -28.125" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_left3" class="/" type="box" group="2" pos="-3.86866 1.01929 0.0005" euler="0 0 -39.375" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_left4" class="/" type="box" group="2" pos="-3.73071 0.881339 0.0005" euler="0 0 -50.625" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_left5" class="/" type="box" group="2" pos="-3.62233 0.719127 0.0005" euler="0 0 -61.875" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_left6" class="/" type="box" group="2" pos="-3.54767 0.538887 0.0005" euler="0 0 -73.125" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_left7" class="/" type="box" group="2" pos="-3.50961 0.347545 0.0005" euler="0 0 -84.375" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_left8" class="/" type="box" group="2" pos="-3.5 0 0.0005" euler="0 0 -90" size="0.255 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_left9" class="/" type="box" group="2" pos="-3.50961 -0.347545 0.0005" euler="0 0 -95.625" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_left10" class="/" type="box" group="2" pos="-3.54767 -0.538887 0.0005" euler="0 0 -106.875" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_left11" class="/" type="box" group="2" pos="-3.62233 -0.719127 0.0005" euler="0 0 -118.125" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_left12" class="/" type="box" group="2" pos="-3.73071 -0.881339 0.0005" euler="0 0 -129.375" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_left13" class="/" type="box" group="2" pos="-3.86866 -1.01929 0.0005" euler="0 0 -140.625" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_left14" class="/" type="box" group="2" pos="-4.03087 -1.12767 0.0005" euler="0 0 -151.875" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_left15" class="/" type="box" group="2" pos="-4.21111 -1.20233 0.0005" euler="0 0 -163.125" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <site name="line_defense_left16" class="/" type="box" group="2" pos="-4.40245 -1.24039 0.0005" euler="0 0 -174.375" size="0.103017 0.005 0.0005" rgba="1 1 1 1"/>
    <geom name="wall_north" class="/" type="box" contype="1" conaffinity="0" group="1" size="5.3 0.05 0.08" pos="0 3.75 0.08" rgba="0.1 0.1 0.1 1"/>
    <geom name="wall_south" class="/" type="box" contype="1" conaffinity="0" group="1" size="5.3 0.05 0.08" pos="0 -3.75 0.08" rgba="0.1 0.1 0.1 1"/>
    <geom name="wall_east" class="/" type="box" contype="1" conaffinity="0" group="1" size="0.05 3.7 0.08" pos="5.25 0 0.08" rgba="0.1 0.1 0.1 1"/>
    <geom name="wall_west" class="/" type="box" contype="1" conaffinity="0" group="1" size="0.05 3.7 0.08" pos="-5.25 0 0.08" rgba="0.1 0.1 0.1 1"/>
    <geom name="goal_right_side_l" class="/" type="box" contype="1" conaffinity="0" group="1" size="0.1 0.01 0.08" pos="4.6 0.51 0.08" rgba="0.85 0.85 0.85 1"/>
    <geom name="goal_right_side_r" class="/" type="box" contype="1" conaffinity="0" group="1" size="0.1 0.01 0.08" pos="4.6 -0.51 0.08" rgba="0.85 0.85 0.85 1"/>
    <geom name="goal_right_back" class="/" type="box" contype="1" conaffinity="0" group="1" size="0.01 0.52 0.08" pos="4.69 0 0.08" rgba="0.85 0.85 0.85 1"/>
    <geom name="goal_right_crossbar" class="/" type="box" contype="1" conaffinity="0" group="1" size="0.01 0.52 0.005" pos="4.51 0 0.16" rgba="0.85 0.85 0.85 1"/>
    <geom name="goal_left_side_l" class="/" type="box" contype="1" conaffinity="0" group="1" size="0.1 0.01 0.08" pos="-4.6 0.51 0.08" rgba="0.85 0.85 0.85 1"/>
    <geom name="goal_left_side_r" class="/" type="box" contype="1" conaffinity="0" group="1" size="0.1 0.01 0.08" pos="-4.6 -0.51 0.08" rgba="0.85 0.85 0.85 1"/>
    <geom name="goal_left_back" class="/" type="box" contype="1" conaffinity="0" group="1" size="0.01 0.52 0.08" pos="-4.69 0 0.08" rgba="0.85 0.85 0.85 1"/>
    <geom name="goal_left_crossbar" class="/" type="box" contype="1" conaffinity="0" group="1" size="0.01 0.52 0.005" pos="-4.51 0 0.16" rgba="0.85 0.85 0.85 1"/>
    <body name="ball" pos="0 0 0.0215">
      <freejoint name="ball"/>
      <inertial pos="0 0 0" mass="0.046" diaginertia="1.27581e-05 1.27581e-05 1.27581e-05"/>
      <geom name="ball" class="/" type="sphere" contype="4" conaffinity="3" condim="3" size="0.0215" friction="0.3 0.005 0.0001" density="0" solmix="1000" solref="0.005 0.3" rgba="1 0.45 0 1"/>
    </body>
    <body name="yellow0/">
      <body name="yellow0/base" childclass="yellow0/ssl_robot">
        <joint name="yellow0/x" type="slide" axis="1 0 0" damping="0.6"/>
        <joint name="yellow0/y" type="slide" axis="0 1 0" damping="0.6"/>
        <joint name="yellow0/yaw" type="hinge" axis="0 0 1" damping="0.002"/>
        <inertial pos="0 0 0.04" mass="2.4" diaginertia="0.0061 0.0061 0.00972"/>
        <geom name="yellow0/hull_ball" class="yellow0/hull_ball" type="mesh" mesh="yellow0/hull"/>
        <geom name="yellow0/hull_robot" class="yellow0/hull_robot" type="cylinder" size="0.09 0.07" pos="0 0 0.075"/>
        <geom name="yellow0/guard_left" class="yellow0/hull_ball" type="box" size="0.0106 0.003 0.012" pos="0.0935 0.0285 0.014"/>
        <geom name="yellow0/guard_right" class="yellow0/hull_ball" type="box" size="0.0106 0.003 0.012" pos="0.0935 -0.0285 0.014"/>
        <geom name="yellow0/shell" class="yellow0/visual" type="mesh" mesh="yellow0/hull" rgba="0.15 0.15 0.15 1"/>
        <geom name="yellow0/team_dot" class="yellow0/visual" type="cylinder" size="0.025 0.001" pos="0 0 0.149" rgba="0.95 0.85 0.1 1"/>
        <geom name="yellow0/heading" class="yellow0/visual" type="box" size="0.02 0.004 0.001" pos="0.055 0 0.149" rgba="1 1 1 1"/>
        <site name="yellow0/wheel1" class="yellow0/wheel" pos="0.039 0.0675 0" euler="0 0 150"/>
        <site name="yellow0/wheel2" class="yellow0/wheel" pos="-0.0552 0.0552 0" euler="0 0 225"/>
        <site name="yellow0/wheel3" class="yellow0/wheel" pos="-0.0552 -0.0552 0" euler="0 0 315"/>
        <site name="yellow0/wheel4" class="yellow0/wheel" pos="0.039 -0.0675 0" euler="0 0 30"/>
        <site name="yellow0/mouth" group="4" pos="0.0829 0 0.0215" size="0.005"/>
        <body name="yellow0/kicker" pos="0.0796 0 0.0245">
          <joint name="yellow0/kicker" type="slide" axis="1 0 0" solreflimit="0.004 1" stiffness="60" range="-0.001 0.02" damping="1"/>
          <inertial pos="0 0 0" mass="0.1" diaginertia="2e-05 2e-05 2e-05"/>
          <geom name="yellow0/kicker_plate" class="yellow0/hull_ball" type="box" condim="1" priority="1" size="0.004 0.033 0.012" solref="0.004 1" solimp="0.95 0.99 0.001" margin="0.001" euler="0 10 0"/>
        </body>
        <body name="yellow0/dribbler" pos="0.0943 0 0.0488">
          <joint name="yellow0/dribbler" type="hinge" axis="0 1 0" damping="1e-05"/>
          <inertial pos="0 0 0" mass="0.02" diaginertia="1e-06 1e-06 1e-06"/>
          <geom name="yellow0/dribbler_roller" class="yellow0/hull_ball" type="capsule" priority="1" size="0.01 0.03" friction="1 0.005 0.0001" solref="0.02 1" solimp="0.9 0.95 0.001" margin="0.001" euler="90 0 0"/>
        </body>
      </body>
    </body>
    <body name="yellow1/">
      <body name="yellow1/base" childclass="yellow1/ssl_robot">
        <joint name="yellow1/x" type="slide" axis="1 0 0" damping="0.6"/>
        <joint name="yellow1/y" type="slide" axis="0 1 0" damping="0.6"/>
        <joint name="yellow1/yaw" type="hinge" axis="0 0 1" damping="0.002"/>
        <inertial pos="0 0 0.04" mass="2.4" diaginertia="0.0061 0.0061 0.00972"/>
        <geom name="yellow1/hull_ball" class="yellow1/hull_ball" type="mesh" mesh="yellow1/hull"/>
        <geom name="yellow1/hull_robot" class="yellow1/hull_robot" type="cylinder" size="0.09 0.07" pos="0 0 0.075"/>
        <geom name="yellow1/guard_left" class="yellow1/hull_ball" type="box" size="0.0106 0.003 0.012" pos="0.0935 0.0285 0.014"/>
        <geom name="yellow1/guard_right" class="yellow1/hull_ball" type="box" size="0.0106 0.003 0.012" pos="0.0935 -0.0285 0.014"/>
        <geom name="yellow1/shell" class="yellow1/visual" type="mesh" mesh="yellow1/hull" rgba="0.15 0.15 0.15 1"/>
        <geom name="yellow1/team_dot" class="yellow1/visual" type="cylinder" size="0.025 0.001" pos="0 0 0.149" rgba="0.95 0.85 0.1 1"/>
        <geom name="yellow1/heading" class="yellow1/visual" type="box" size="0.02 0.004 0.001" pos="0.055 0 0.149" rgba="1 1 1 1"/>
        <site name="yellow1/wheel1" class="yellow1/wheel" pos="0.039 0.0675 0" euler="0 0 150"/>
        <site name="yellow1/wheel2" class="yellow1/wheel" pos="-0.0552 0.0552 0" euler="0 0 225"/>
        <site name="yellow1/wheel3" class="yellow1/wheel" pos="-0.0552 -0.0552 0" euler="0 0 315"/>
        <site name="yellow1/wheel4" class="yellow1/wheel" pos="0.039 -0.0675 0" euler="0 0 30"/>
        <site name="yellow1/mouth" group="4" pos="0.0829 0 0.0215" size="0.005"/>
        <body name="yellow1/kicker" pos="0.0796 0 0.0245">
          <joint name="yellow1/kicker" type="slide" axis="1 0 0" solreflimit="0.004 1" stiffness="60" range="-0.001 0.02" damping="1"/>
          <inertial pos="0 0 0" mass="0.1" diaginertia="2e-05 2e-05 2e-05"/>
          <geom name="yellow1/kicker_plate" class="yellow1/hull_ball" type="box" condim="1" priority="1" size="0.004 0.033 0.012" solref="0.004 1" solimp="0.95 0.99 0.001" margin="0.001" euler="0 10 0"/>
        </body>
        <body name="yellow1/dribbler" pos="0.0943 0 0.0488">
          <joint name="yellow1/dribbler" type="hinge" axis="0 1 0" damping="1e-05"/>
          <inertial pos="0 0 0" mass="0.02" diaginertia="1e-06 1e-06 1e-06"/>
          <geom name="yellow1/dribbler_roller" class="yellow1/hull_ball" type="capsule" priority="1" size="0.01 0.03" friction="1 0.005 0.0001" solref="0.02 1" solimp="0.9 0.95 0.001" margin="0.001" euler="90 0 0"/>
        </body>
      </body>
    </body>
    <body name="yellow2/">
      <body name="yellow2/base" childclass="yellow2/ssl_robot">
        <joint name="yellow2/x" type="slide" axis="1 0 0" damping="0.6"/>
        <joint name="yellow2/y" type="slide" axis="0 1 0" damping="0.6"/>
        <joint name="yellow2/yaw" type="hinge" axis="0 0 1" damping="0.002"/>
        <inertial pos="0 0 0.04" mass="2.4" diaginertia="0.0061 0.0061 0.00972"/>
        <geom name="yellow2/hull_ball" class="yellow2/hull_ball" type="mesh" mesh="yellow2/hull"/>
        <geom name="yellow2/hull_robot" class="yellow2/hull_robot" type="cylinder" size="0.09 0.07" pos="0 0 0.075"/>
        <geom name="yellow2/guard_left" class="yellow2/hull_ball" type="box" size="0.0106 0.003 0.012" pos="0.0935 0.0285 0.014"/>
        <geom name="yellow2/guard_right" class="yellow2/hull_ball" type="box" size="0.0106 0.003 0.012" pos="0.0935 -0.0285 0.014"/>
        <geom name="yellow2/shell" class="yellow2/visual" type="mesh" mesh="yellow2/hull" rgba="0.15 0.15 0.15 1"/>
        <geom name="yellow2/team_dot" class="yellow2/visual" type="cylinder" size="0.025 0.001" pos="0 0 0.149" rgba="0.95 0.85 0.1 1"/>
        <geom name="yellow2/heading" class="yellow2/visual" type="box" size="0.02 0.004 0.001" pos="0.055 0 0.149" rgba="1 1 1 1"/>
        <site name="yellow2/wheel1" class="yellow2/wheel" pos="0.039 0.0675 0" euler="0 0 150"/>
        <site name="yellow2/wheel2" class="yellow2/wheel" pos="-0.0552 0.0552 0" euler="0 0 225"/>
        <site name="yellow2/wheel3" class="yellow2/wheel" pos="-0.0552 -0.0552 0" euler="0 0 315"/>
        <site name="yellow2/wheel4" class="yellow2/wheel" pos="0.039 -0.0675 0" euler="0 0 30"/>
        <site name="yellow2/mouth" group="4" pos="0.0829 0 0.0215" size="0.005"/>
        <body name="yellow2/kicker" pos="0.0796 0 0.0245">
          <joint name="yellow2/kicker" type="slide" axis="1 0 0" solreflimit="0.004 1" stiffness="60" range="-0.001 0.02" damping="1"/>
          <inertial pos="0 0 0" mass="0.1" diaginertia="2e-05 2e-05 2e-05"/>
          <geom name="yellow2/kicker_plate" class="yellow2/hull_ball" type="box" condim="1" priority="1" size="0.004 0.033 0.012" solref="0.004 1" solimp="0.95 0.99 0.001" margin="0.001" euler="0 10 0"/>
        </body>
        <body name="yellow2/dribbler" pos="0.0943 0 0.0488">
          <joint name="yellow2/dribbler" type="hinge" axis="0 1 0" damping="1e-05"/>
          <inertial pos="0 0 0" mass="0.02" diaginertia="1e-06 1e-06 1e-06"/>
          <geom name="yellow2/dribbler_roller" class="yellow2/hull_ball" type="capsule" priority="1" size="0.01 0.03" friction="1 0.005 0.0001" solref="0.02 1" solimp="0.9 0.95 0.001" margin="0.001" euler="90 0 0"/>
        </body>
      </body>
    </body>
    <body name="yellow3/">
      <body name="yellow3/base" childclass="yellow3/ssl_robot">
        <joint name="yellow3/x" type="slide" axis="1 0 0" damping="0.6"/>
        <joint name="yellow3/y" type="slide" axis="0 1 0" damping="0.6"/>
        <joint name="yellow3/yaw" type="hinge" axis="0 0 1" damping="0.002"/>
        <inertial pos="0 0 0.04" mass="2.4" diaginertia="0.0061 0.0061 0.00972"/>
        <geom name="yellow3/hull_ball" class="yellow3/hull_ball" type="mesh" mesh="yellow3/hull"/>
        <geom name="yellow3/hull_robot" class="yellow3/hull_robot" type="cylinder" size="0.09 0.07" pos="0 0 0.075"/>
        <geom name="yellow3/guard_left" class="yellow3/hull_ball" type="box" size="0.0106 0.003 0.012" pos="0.0935 0.0285 0.014"/>
        <geom name="yellow3/guard_right" class="yellow3/hull_ball" type="box" size="0.0106 0.003 0.012" pos="0.0935 -0.0285 0.014"/>
        <geom name="yellow3/shell" class="yellow3/visual" type="mesh" mesh="yellow3/hull" rgba="0.15 0.15 0.15 1"/>
        <geom name="yellow3/team_dot" class="yellow3/visual" type="cylinder" size="0.025 0.001" pos="0 0 0.149" rgba="0.95 0.85 0.1 1"/>
        <geom name="yellow3/heading" class="yellow3/visual" type="box" size="0.02 0.004 0.001" pos="0.055 0 0.149" rgba="1 1 1 1"/>
        <site name="yellow3/wheel1" class="yellow3/wheel" pos="0.039 0.0675 0" euler="0 0 150"/>
        <site name="yellow3/wheel2" class="yellow3/wheel" pos="-0.0552 0.0552 0" euler="0 0 225"/>
        <site name="yellow3/wheel3" class="yellow3/wheel" pos="-0.0552 -0.0552 0" euler="0 0 315"/>
        <site name="yellow3/wheel4" class="yellow3/wheel" pos="0.039 -0.0675 0" euler="0 0 30"/>
        <site name="yellow3/mouth" group="4" pos="0.0829 0 0.0215" size="0.005"/>
        <body name="yellow3/kicker" pos="0.0796 0 0.0245">
          <joint name="yellow3/kicker" type="slide" axis="1 0 0" solreflimit="0.004 1" stiffness="60" range="-0.001 0.02" damping="1"/>
          <inertial pos="0 0 0" mass="0.1" diaginertia="2e-05 2e-05 2e-05"/>
          <geom name="yellow3/kicker_plate" class="yellow3/hull_ball" type="box" condim="1" priority="1" size="0.004 0.033 0.012" solref="0.004 1" solimp="0.95 0.99 0.001" margin="0.001" euler="0 10 0"/>
        </body>
        <body name="yellow3/dribbler" pos="0.0943 0 0.0488">
          <joint name="yellow3/dribbler" type="hinge" axis="0 1 0" damping="1e-05"/>
          <inertial pos="0 0 0" mass="0.02" diaginertia="1e-06 1e-06 1e-06"/>
          <geom name="yellow3/dribbler_roller" class="yellow3/hull_ball" type="capsule" priority="1" size="0.01 0.03" friction="1 0.005 0.0001" solref="0.02 1" solimp="0.9 0.95 0.001" margin="0.001" euler="90 0 0"/>
        </body>
      </body>
    </body>
    <body name="yellow4/">
      <body name="yellow4/base" childclass="yellow4/ssl_robot">
        <joint name="yellow4/x" type="slide" axis="1 0 0" damping="0.6"/>
        <joint name="yellow4/y" type="slide" axis="0 1 0" damping="0.6"/>
        <joint name="yellow4/yaw" type="hinge" axis="0 0 1" damping="0.002"/>
        <inertial pos="0 0 0.04" mass="2.4" diaginertia="0.0061 0.0061 0.00972"/>
        <geom name="yellow4/hull_ball" class="yellow4/hull_ball" type="mesh" mesh="yellow4/hull"/>
        <geom name="yellow4/hull_robot" class="yellow4/hull_robot" type="cylinder" size="0.09 0.07" pos="0 0 0.075"/>
        <geom name="yellow4/guard_left" class="yellow4/hull_ball" type="box" size="0.0106 0.003 0.012" pos="0.0935 0.0285 0.014"/>
        <geom name="yellow4/guard_right" class="yellow4/hull_ball" type="box" size="0.0106 0.003 0.012" pos="0.0935 -0.0285 0.014"/>
        <geom name="yellow4/shell" class="yellow4/visual" type="mesh" mesh="yellow4/hull" rgba="0.15 0.15 0.15 1"/>
        <geom name="yellow4/team_dot" class="yellow4/visual" type="cylinder" size="0.025 0.001" pos="0 0 0.149" rgba="0.95 0.85 0.1 1"/>
        <geom name="yellow4/heading" class="yellow4/visual" type="box" size="0.02 0.004 0.001" pos="0.055 0 0.149" rgba="1 1 1 1"/>
        <site name="yellow4/wheel1" class="yellow4/wheel" pos="0.039 0.0675 0" euler="0 0 150"/>
        <site name="yellow4/wheel2" class="yellow4/wheel" pos="-0.0552 0.0552 0" euler="0 0 225"/>
        <site name="yellow4/wheel3" class="yellow4/wheel" pos="-0.0552 -0.0552 0" euler="0 0 315"/>
        <site name="yellow4/wheel4" class="yellow4/wheel" pos="0.039 -0.0675 0" euler="0 0 30"/>
        <site name="yellow4/mouth" group="4" pos="0.0829 0 0.0215" size="0.005"/>
        <body name="yellow4/kicker" pos="0.0796 0 0.0245">
          <joint name="yellow4/kicker" type="slide" axis="1 0 0" solreflimit="0.004 1" stiffness="60" range="-0.001 0.02" damping="1"/>
          <inertial pos="0 0 0" mass="0.1" diaginertia="2e-05 2e-05 2e-05"/>
          <geom name="yellow4/kicker_plate" class="yellow4/hull_ball" type="box" condim="1" priority="1" size="0.004 0.033 0.012" solref="0.004 1" solimp="0.95 0.99 0.001" margin="0.001" euler="0 10 0"/>
        </body>
        <body name="yellow4/dribbler" pos="0.0943 0 0.0488">
          <joint name="yellow4/dribbler" type="hinge" axis="0 1 0" damping="1e-05"/>
          <inertial pos="0 0 0" mass="0.02" diaginertia="1e-06 1e-06 1e-06"/>
          <geom name="yellow4/dribbler_roller" class="yellow4/hull_ball" type="capsule" priority="1" size="0.01 0.03" friction="1 0.005 0.0001" solref="0.02 1" solimp="0.9 0.95 0.001" margin="0.001" euler="90 0 0"/>
        </body>
      </body>
    </body>
    <body name="yellow5/">
      <body name="yellow5/base" childclass="yellow5/ssl_robot">
        <joint name="yellow5/x" type="slide" axis="1 0 0" damping="0.6"/>
        <joint name="yellow5/y" type="slide" axis="0 1 0" damping="0.6"/>
        <joint name="yellow5/yaw" type="hinge" axis="0 0 1" damping="0.002"/>
        <inertial pos="0 0 0.04" mass="2.4" diaginertia="0.0061 0.0061 0.00972"/>
        <geom name="yellow5/hull_ball" class="yellow5/hull_ball" type="mesh" mesh="yellow5/hull"/>
        <geom name="yellow5/hull_robot" class="yellow5/hull_robot" type="cylinder" size="0.09 0.07" pos="0 0 0.075"/>
        <geom name="yellow5/guard_left" class="yellow5/hull_ball" type="box" size="0.0106 0.003 0.012" pos="0.0935 0.0285 0.014"/>
        <geom name="yellow5/guard_right" class="yellow5/hull_ball" type="box" size="0.0106 0.003 0.012" pos="0.0935 -0.0285 0.014"/>
        <geom name="yellow5/shell" class="yellow5/visual" type="mesh" mesh="yellow5/hull" rgba="0.15 0.15 0.15 1"/>
        <geom name="yellow5/team_dot" class="yellow5/visual" type="cylinder" size="0.025 0.001" pos="0 0 0.149" rgba="0.95 0.85 0.1 1"/>
        <geom name="yellow5/heading" class="yellow5/visual" type="box" size="0.02 0.004 0.001" pos="0.055 0 0.149" rgba="1 1 1 1"/>
        <site name="yellow5/wheel1" class="yellow5/wheel" pos="0.039 0.0675 0" euler="0 0 150"/>
        <site name="yellow5/wheel2" class="yellow5/wheel" pos="-0.0552 0.0552 0" euler="0 0 225"/>
        <site name="yellow5/wheel3" class="yellow5/wheel" pos="-0.0552 -0.0552 0" euler="0 0 315"/>
        <site name="yellow5/wheel4" class="yellow5/wheel" pos="0.039 -0.0675 0" euler="0 0 30"/>
        <site name="yellow5/mouth" group="4" pos="0.0829 0 0.0215" size="0.005"/>
        <body name="yellow5/kicker" pos="0.0796 0 0.0245">
          <joint name="yellow5/kicker" type="slide" axis="1 0 0" solreflimit="0.004 1" stiffness="60" range="-0.001 0.02" damping="1"/>
          <inertial pos="0 0 0" mass="0.1" diaginertia="2e-05 2e-05 2e-05"/>
          <geom name="yellow5/kicker_plate" class="yellow5/hull_ball" type="box" condim="1" priority="1" size="0.004 0.033 0.012" solref="0.004 1" solimp="0.95 0.99 0.001" margin="0.001" euler="0 10 0"/>
        </body>
        <body name="yellow5/dribbler" pos="0.0943 0 0.0488">
          <joint name="yellow5/dribbler" type="hinge" axis="0 1 0" damping="1e-05"/>
          <inertial pos="0 0 0" mass="0.02" diaginertia="1e-06 1e-06 1e-06"/>
          <geom name="yellow5/dribbler_roller" class="yellow5/hull_ball" type="capsule" priority="1" size="0.01 0.03" friction="1 0.005 0.0001" solref="0.02 1" solimp="0.9 0.95 0.001" margin="0.001" euler="90 0 0"/>
        </body>
      </body>
    </body>
    <body name="blue0/">
      <body name="blue0/base" childclass="blue0/ssl_robot">
        <joint name="blue0/x" type="slide" axis="1 0 0" damping="0.6"/>
        <joint name="blue0/y" type="slide" axis="0 1 0" damping="0.6"/>
        <joint name="blue0/yaw" type="hinge" axis="0 0 1" damping="0.002"/>
        <inertial pos="0 0 0.04" mass="2.4" diaginertia="0.0061 0.0061 0.00972"/>
        <geom name="blue0/hull_ball" class="blue0/hull_ball" type="mesh" mesh="blue0/hull"/>
        <geom name="blue0/hull_robot" class="blue0/hull_robot" type="cylinder" size="0.09 0.07" pos="0 0 0.075"/>
        <geom name="blue0/guard_left" class="blue0/hull_ball" type="box" size="0.0106 0.003 0.012" pos="0.0935 0.0285 0.014"/>
        <geom name="blue0/guard_right" class="blue0/hull_ball" type="box" size="0.0106 0.003 0.012" pos="0.0935 -0.0285 0.014"/>
        <geom name="blue0/shell" class="blue0/visual" type="mesh" mesh="blue0/hull" rgba="0.15 0.15 0.15 1"/>
        <geom name="blue0/team_dot" class="blue0/visual" type="cylinder" size="0.025 0.001" pos="0 0 0.149" rgba="0.1 0.35 0.95 1"/>
        <geom name="blue0/heading" class="blue0/visual" type="box" size="0.02 0.004 0.001" pos="0.055 0 0.149" rgba="1 1 1 1"/>
        <site name="blue0/wheel1" class="blue0/wheel" pos="0.039 0.0675 0" euler="0 0 150"/>
        <site name="blue0/wheel2" class="blue0/wheel" pos="-0.0552 0.0552 0" euler="0 0 225"/>
        <site name="blue0/wheel3" class="blue0/wheel" pos="-0.0552 -0.0552 0" euler="0 0 315"/>
        <site name="blue0/wheel4" class="blue0/wheel" pos="0.039 -0.0675 0" euler="0 0 30"/>
        <site name="blue0/mouth" group="4" pos="0.0829 0 0.0215" size="0.005"/>
        <body name="blue0/kicker" pos="0.0796 0 0.0245">
          <joint name="blue0/kicker" type="slide" axis="1 0 0" solreflimit="0.004 1" stiffness="60" range="-0.001 0.02" damping="1"/>
          <inertial pos="0 0 0" mass="0.1" diaginertia="2e-05 2e-05 2e-05"/>
          <geom name="blue0/kicker_plate" class="blue0/hull_ball" type="box" condim="1" priority="1" size="0.004 0.033 0.012" solref="0.004 1" solimp="0.95 0.99 0.001" margin="0.001" euler="0 10 0"/>
        </body>
        <body name="blue0/dribbler" pos="0.0943 0 0.0488">
          <joint name="blue0/dribbler" type="hinge" axis="0 1 0" damping="1e-05"/>
          <inertial pos="0 0 0" mass="0.02" diaginertia="1e-06 1e-06 1e-06"/>
          <geom name="blue0/dribbler_roller" class="blue0/hull_ball" type="capsule" priority="1" size="0.01 0.03" friction="1 0.005 0.0001" solref="0.02 1" solimp="0.9 0.95 0.001" margin="0.001" euler="90 0 0"/>
        </body>
      </body>
    </body>
    <body name="blue1/">
      <body name="blue1/base" childclass="blue1/ssl_robot">
        <joint name="blue1/x" type="slide" axis="1 0 0" damping="0.6"/>
        <joint name="blue1/y" type="slide" axis="0 1 0" damping="0.6"/>
        <joint name="blue1/yaw" type="hinge" axis="0 0 1" damping="0.002"/>
        <inertial pos="0 0 0.04" mass="2.4" diaginertia="0.0061 0.0061 0.00972"/>
        <geom name="blue1/hull_ball" class="blue1/hull_ball" type="mesh" mesh="blue1/hull"/>
        <geom name="blue1/hull_robot" class="blue1/hull_robot" type="cylinder" size="0.09 0.07" pos="0 0 0.075"/>
        <geom name="blue1/guard_left" class="blue1/hull_ball" type="box" size="0.0106 0.003 0.012" pos="0.0935 0.0285 0.014"/>
        <geom name="blue1/guard_right" class="blue1/hull_ball" type="box" size="0.0106 0.003 0.012" pos="0.0935 -0.0285 0.014"/>
        <geom name="blue1/shell" class="blue1/visual" type="mesh" mesh="blue1/hull" rgba="0.15 0.15 0.15 1"/>
        <geom name="blue1/team_dot" class="blue1/visual" type="cylinder" size="0.025 0.001" pos="0 0 0.149" rgba="0.1 0.35 0.95 1"/>
        <geom name="blue1/heading" class="blue1/visual" type="box" size="0.02 0.004 0.001" pos="0.055 0 0.149" rgba="1 1 1 1"/>
        <site name="blue1/wheel1" class="blue1/wheel" pos="0.039 0.0675 0" euler="0 0 150"/>
        <site name="blue1/wheel2" class="blue1/wheel" pos="-0.0552 0.0552 0" euler="0 0 225"/>
        <site name="blue1/wheel3" class="blue1/wheel" pos="-0.0552 -0.0552 0" euler="0 0 315"/>
        <site name="blue1/wheel4" class="blue1/wheel" pos="0.039 -0.0675 0" euler="0 0 30"/>
        <site name="blue1/mouth" group="4" pos="0.0829 0 0.0215" size="0.005"/>
        <body name="blue1/kicker" pos="0.0796 0 0.0245">
          <joint name="blue1/kicker" type="slide" axis="1 0 0" solreflimit="0.004 1" stiffness="60" range="-0.001 0.02" damping="1"/>
          <inertial pos="0 0 0" mass="0.1" diaginertia="2e-05 2e-05 2e-05"/>
          <geom name="blue1/kicker_plate" class="blue1/hull_ball" type="box" condim="1" priority="1" size="0.004 0.033 0.012" solref="0.004 1" solimp="0.95 0.99 0.001" margin="0.001" euler="0 10 0"/>
        </body>
        <body name="blue1/dribbler" pos="0.0943 0 0.0488">
          <joint name="blue1/dribbler" type="hinge" axis="0 1 0" damping="1e-05"/>
          <inertial pos="0 0 0" mass="0.02" diaginertia="1e-06 1e-06 1e-06"/>
          <geom name="blue1/dribbler_roller" class="blue1/hull_ball" type="capsule" priority="1" size="0.01 0.03" friction="1 0.005 0.0001" solref="0.02 1" solimp="0.9 0.95 0.001" margin="0.001" euler="90 0 0"/>
        </body>
      </body>
    </body>
    <body name="blue2/">
      <body name="blue2/base" childclass="blue2/ssl_robot">
        <joint name="blue2/x" type="slide" axis="1 0 0" damping="0.6"/>
        <joint name="blue2/y" type="slide" axis="0 1 0" damping="0.6"/>
        <joint name="blue2/yaw" type="hinge" axis="0 0 1" damping="0.002"/>
        <inertial pos="0 0 0.04" mass="2.4" diaginertia="0.0061 0.0061 0.00972"/>
        <geom name="blue2/hull_ball" class="blue2/hull_ball" type="mesh" mesh="blue2/hull"/>
        <geom name="blue2/hull_robot" class="blue2/hull_robot" type="cylinder" size="0.09 0.07" pos="0 0 0.075"/>
        <geom name="blue2/guard_left" class="blue2/hull_ball" type="box" size="0.0106 0.003 0.012" pos="0.0935 0.0285 0.014"/>
        <geom name="blue2/guard_right" class="blue2/hull_ball" type="box" size="0.0106 0.003 0.012" pos="0.0935 -0.0285 0.014"/>
        <geom name="blue2/shell" class="blue2/visual" type="mesh" mesh="blue2/hull" rgba="0.15 0.15 0.15 1"/>
        <geom name="blue2/team_dot" class="blue2/visual" type="cylinder" size="0.025 0.001" pos="0 0 0.149" rgba="0.1 0.35 0.95 1"/>
        <geom name="blue2/heading" class="blue2/visual" type="box" size="0.02 0.004 0.001" pos="0.055 0 0.149" rgba="1 1 1 1"/>
        <site name="blue2/wheel1" class="blue2/wheel" pos="0.039 0.0675 0" euler="0 0 150"/>
        <site name="blue2/wheel2" class="blue2/wheel" pos="-0.0552 0.0552 0" euler="0 0 225"/>
        <site name="blue2/wheel3" class="blue2/wheel" pos="-0.0552 -0.0552 0" euler="0 0 315"/>
        <site name="blue2/wheel4" class="blue2/wheel" pos="0.039 -0.0675 0" euler="0 0 30"/>
        <site name="blue2/mouth" group="4" pos="0.0829 0 0.0215" size="0.005"/>
        <body name="blue2/kicker" pos="0.0796 0 0.0245">
          <joint name="blue2/kicker" type="slide" axis="1 0 0" solreflimit="0.004 1" stiffness="60" range="-0.001 0.02" damping="1"/>
          <inertial pos="0 0 0" mass="0.1" diaginertia="2e-05 2e-05 2e-05"/>
          <geom name="blue2/kicker_plate" class="blue2/hull_ball" type="box" condim="1" priority="1" size="0.004 0.033 0.012" solref="0.004 1" solimp="0.95 0.99 0.001" margin="0.001" euler="0 10 0"/>
        </body>
        <body name="blue2/dribbler" pos="0.0943 0 0.0488">
          <joint name="blue2/dribbler" type="hinge" axis="0 1 0" damping="1e-05"/>
          <inertial pos="0 0 0" mass="0.02" diaginertia="1e-06 1e-06 1e-06"/>
          <geom name="blue2/dribbler_roller" class="blue2/hull_ball" type="capsule" priority="1" size="0.01 0.03" friction="1 0.005 0.0001" solref="0.02 1" solimp="0.9 0.95 0.001" margin="0.001" euler="90 0 0"/>
        </body>
      </body>
    </body>
    <body name="blue3/">
      <body name="blue3/base" childclass="blue3/ssl_robot">
        <joint name="blue3/x" type="slide" axis="1 0 0" damping="0.6"/>
        <joint name="blue3/y" type="slide" axis="0 1 0" damping="0.6"/>
        <joint name="blue3/yaw" type="hinge" axis="0 0 1" damping="0.002"/>
        <inertial pos="0 0 0.04" mass="2.4" diaginertia="0.0061 0.0061 0.00972"/>
        <geom name="blue3/hull_ball" class="blue3/hull_ball" type="mesh" mesh="blue3/hull"/>
        <geom name="blue3/hull_robot" class="blue3/hull_robot" type="cylinder" size="0.09 0.07" pos="0 0 0.075"/>
        <geom name="blue3/guard_left" class="blue3/hull_ball" type="box" size="0.0106 0.003 0.012" pos="0.0935 0.0285 0.014"/>
        <geom name="blue3/guard_right" class="blue3/hull_ball" type="box" size="0.0106 0.003 0.012" pos="0.0935 -0.0285 0.014"/>
        <geom name="blue3/shell" class="blue3/visual" type="mesh" mesh="blue3/hull" rgba="0.15 0.15 0.15 1"/>
        <geom name="blue3/team_dot" class="blue3/visual" type="cylinder" size="0.025 0.001" pos="0 0 0.149" rgba="0.1 0.35 0.95 1"/>
        <geom name="blue3/heading" class="blue3/visual" type="box" size="0.02 0.004 0.001" pos="0.055 0 0.149" rgba="1 1 1 1"/>
        <site name="blue3/wheel1" class="blue3/wheel" pos="0.039 0.0675 0" euler="0 0 150"/>
        <site name="blue3/wheel2" class="blue3/wheel" pos="-0.0552 0.0552 0" euler="0 0 225"/>
        <site name="blue3/wheel3" class="blue3/wheel" pos="-0.0552 -0.0552 0" euler="0 0 315"/>
        <site name="blue3/wheel4" class="blue3/wheel" pos="0.039 -0.0675 0" euler="0 0 30"/>
        <site name="blue3/mouth" group="4" pos="0.0829 0 0.0215" size="0.005"/>
        <body name="blue3/kicker" pos="0.0796 0 0.0245">
          <joint name="blue3/kicker" type="slide" axis="1 0 0" solreflimit="0.004 1" stiffness="60" range="-0.001 0.02" damping="1"/>
          <inertial pos="0 0 0" mass="0.1" diaginertia="2e-05 2e-05 2e-05"/>
          <geom name="blue3/kicker_plate" class="blue3/hull_ball" type="box" condim="1" priority="1" size="0.004 0.033 0.012" solref="0.004 1" solimp="0.95 0.99 0.001" margin="0.001" euler="0 10 0"/>
        </body>
        <body name="blue3/dribbler" pos="0.0943 0 0.0488">
          <joint name="blue3/dribbler" type="hinge" axis="0 1 0" damping="1e-05"/>
          <inertial pos="0 0 0" mass="0.02" diaginertia="1e-06 1e-06 1e-06"/>
          <geom name="blue3/dribbler_roller" class="blue3/hull_ball" type="capsule" priority="1" size="0.01 0.03" friction="1 0.005 0.0001" solref="0.02 1" solimp="0.9 0.95 0.001" margin="0.001" euler="90 0 0"/>
        </body>
      </body>
    </body>
    <body name="blue4/">
      <body name="blue4/base" childclass="blue4/ssl_robot">
        <joint name="blue4/x" type="slide" axis="1 0 0" damping="0.6"/>
        <joint name="blue4/y" type="slide" axis="0 1 0" damping="0.6"/>
        <joint name="blue4/yaw" type="hinge" axis="0 0 1" damping="0.002"/>
        <inertial pos="0 0 0.04" mass="2.4" diaginertia="0.0061 0.0061 0.00972"/>
        <geom name="blue4/hull_ball" class="blue4/hull_ball" type="mesh" mesh="blue4/hull"/>
        <geom name="blue4/hull_robot" class="blue4/hull_robot" type="cylinder" size="0.09 0.07" pos="0 0 0.075"/>
        <geom name="blue4/guard_left" class="blue4/hull_ball" type="box" size="0.0106 0.003 0.012" pos="0.0935 0.0285 0.014"/>
        <geom name="blue4/guard_right" class="blue4/hull_ball" type="box" size="0.0106 0.003 0.012" pos="0.0935 -0.0285 0.014"/>
        <geom name="blue4/shell" class="blue4/visual" type="mesh" mesh="blue4/hull" rgba="0.15 0.15 0.15 1"/>
        <geom name="blue4/team_dot" class="blue4/visual" type="cylinder" size="0.025 0.001" pos="0 0 0.149" rgba="0.1 0.35 0.95 1"/>
        <geom name="blue4/heading" class="blue4/visual" type="box" size="0.02 0.004 0.001" pos="0.055 0 0.149" rgba="1 1 1 1"/>
        <site name="blue4/wheel1" class="blue4/wheel" pos="0.039 0.0675 0" euler="0 0 150"/>
        <site name="blue4/wheel2" class="blue4/wheel" pos="-0.0552 0.0552 0" euler="0 0 225"/>
        <site name="blue4/wheel3" class="blue4/wheel" pos="-0.0552 -0.0552 0" euler="0 0 315"/>
        <site name="blue4/wheel4" class="blue4/wheel" pos="0.039 -0.0675 0" euler="0 0 30"/>
        <site name="blue4/mouth" group="4" pos="0.0829 0 0.0215" size="0.005"/>
        <body name="blue4/kicker" pos="0.0796 0 0.0245">
          <joint name="blue4/kicker" type="slide" axis="1 0 0" solreflimit="0.004 1" stiffness="60" range="-0.001 0.02" damping="1"/>
          <inertial pos="0 0 0" mass="0.1" diaginertia="2e-05 2e-05 2e-05"/>
          <geom name="blue4/kicker_plate" class="blue4/hull_ball" type="box" condim="1" priority="1" size="0.004 0.033 0.012" solref="0.004 1" solimp="0.95 0.99 0.001" margin="0.001" euler="0 10 0"/>
        </body>
        <body name="blue4/dribbler" pos="0.0943 0 0.0488">
          <joint name="blue4/dribbler" type="hinge" axis="0 1 0" damping="1e-05"/>
          <inertial pos="0 0 0" mass="0.02" diaginertia="1e-06 1e-06 1e-06"/>
          <geom name="blue4/dribbler_roller" class="blue4/hull_ball" type="capsule" priority="1" size="0.01 0.03" friction="1 0.005 0.0001" solref="0.02 1" solimp="0.9 0.95 0.001" margin="0.001" euler="90 0 0"/>
        </body>
      </body>
    </body>
    <body name="blue5/">
      <body name="blue5/base" childclass="blue5/ssl_robot">
        <joint name="blue5/x" type="slide" axis="1 0 0" damping="0.6"/>
        <joint name="blue5/y" type="slide" axis="0 1 0" damping="0.6"/>
        <joint name="blue5/yaw" type="hinge" axis="0 0 1" damping="0.002"/>
        <inertial pos="0 0 0.04" mass="2.4" diaginertia="0.0061 0.0061 0.00972"/>
        <geom name="blue5/hull_ball" class="blue5/hull_ball" type="mesh" mesh="blue5/hull"/>
        <geom name="blue5/hull_robot" class="blue5/hull_robot" type="cylinder" size="0.09 0.07" pos="0 0 0.075"/>
        <geom name="blue5/guard_left" class="blue5/hull_ball" type="box" size="0.0106 0.003 0.012" pos="0.0935 0.0285 0.014"/>
        <geom name="blue5/guard_right" class="blue5/hull_ball" type="box" size="0.0106 0.003 0.012" pos="0.0935 -0.0285 0.014"/>
        <geom name="blue5/shell" class="blue5/visual" type="mesh" mesh="blue5/hull" rgba="0.15 0.15 0.15 1"/>
        <geom name="blue5/team_dot" class="blue5/visual" type="cylinder" size="0.025 0.001" pos="0 0 0.149" rgba="0.1 0.35 0.95 1"/>
        <geom name="blue5/heading" class="blue5/visual" type="box" size="0.02 0.004 0.001" pos="0.055 0 0.149" rgba="1 1 1 1"/>
        <site name="blue5/wheel1" class="blue5/wheel" pos="0.039 0.0675 0" euler="0 0 150"/>
        <site name="blue5/wheel2" class="blue5/wheel" pos="-0.0552 0.0552 0" euler="0 0 225"/>
        <site name="blue5/wheel3" class="blue5/wheel" pos="-0.0552 -0.0552 0" euler="0 0 315"/>
        <site name="blue5/wheel4" class="blue5/wheel" pos="0.039 -0.0675 0" euler="0 0 30"/>
        <site name="blue5/mouth" group="4" pos="0.0829 0 0.0215" size="0.005"/>
        <body name="blue5/kicker" pos="0.0796 0 0.0245">
          <joint name="blue5/kicker" type="slide" axis="1 0 0" solreflimit="0.004 1" stiffness="60" range="-0.001 0.02" damping="1"/>
          <inertial pos="0 0 0" mass="0.1" diaginertia="2e-05 2e-05 2e-05"/>
          <geom name="blue5/kicker_plate" class="blue5/hull_ball" type="box" condim="1" priority="1" size="0.004 0.033 0.012" solref="0.004 1" solimp="0.95 0.99 0.001" margin="0.001" euler="0 10 0"/>
        </body>
        <body name="blue5/dribbler" pos="0.0943 0 0.0488">
          <joint name="blue5/dribbler" type="hinge" axis="0 1 0" damping="1e-05"/>
          <inertial pos="0 0 0" mass="0.02" diaginertia="1e-06 1e-06 1e-06"/>
          <geom name="blue5/dribbler_roller" class="blue5/hull_ball" type="capsule" priority="1" size="0.01 0.03" friction="1 0.005 0.0001" solref="0.02 1" solimp="0.9 0.95 0.001" margin="0.001" euler="90 0 0"/>
        </body>
      </body>
    </body>
  </worldbody>
  <contact>
    <pair name="ball_floor" class="/" geom1="ball" geom2="floor" condim="6" friction="0.306 0.306 0.005 0.00096 0.00096" solimp="0.01 0.95 0.002"/>
  </contact>
  <actuator>
    <velocity name="yellow0/wheel1" class="yellow0/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="yellow0/wheel1" kv="40"/>
    <velocity name="yellow0/wheel2" class="yellow0/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="yellow0/wheel2" kv="40"/>
    <velocity name="yellow0/wheel3" class="yellow0/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="yellow0/wheel3" kv="40"/>
    <velocity name="yellow0/wheel4" class="yellow0/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="yellow0/wheel4" kv="40"/>
    <motor name="yellow0/kicker" class="yellow0/" ctrlrange="0 400" gear="1" joint="yellow0/kicker"/>
    <velocity name="yellow0/dribbler" class="yellow0/" ctrlrange="-400 400" forcerange="-0.05 0.05" joint="yellow0/dribbler" kv="0.0005"/>
    <velocity name="yellow1/wheel1" class="yellow1/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="yellow1/wheel1" kv="40"/>
    <velocity name="yellow1/wheel2" class="yellow1/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="yellow1/wheel2" kv="40"/>
    <velocity name="yellow1/wheel3" class="yellow1/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="yellow1/wheel3" kv="40"/>
    <velocity name="yellow1/wheel4" class="yellow1/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="yellow1/wheel4" kv="40"/>
    <motor name="yellow1/kicker" class="yellow1/" ctrlrange="0 400" gear="1" joint="yellow1/kicker"/>
    <velocity name="yellow1/dribbler" class="yellow1/" ctrlrange="-400 400" forcerange="-0.05 0.05" joint="yellow1/dribbler" kv="0.0005"/>
    <velocity name="yellow2/wheel1" class="yellow2/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="yellow2/wheel1" kv="40"/>
    <velocity name="yellow2/wheel2" class="yellow2/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="yellow2/wheel2" kv="40"/>
    <velocity name="yellow2/wheel3" class="yellow2/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="yellow2/wheel3" kv="40"/>
    <velocity name="yellow2/wheel4" class="yellow2/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="yellow2/wheel4" kv="40"/>
    <motor name="yellow2/kicker" class="yellow2/" ctrlrange="0 400" gear="1" joint="yellow2/kicker"/>
    <velocity name="yellow2/dribbler" class="yellow2/" ctrlrange="-400 400" forcerange="-0.05 0.05" joint="yellow2/dribbler" kv="0.0005"/>
    <velocity name="yellow3/wheel1" class="yellow3/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="yellow3/wheel1" kv="40"/>
    <velocity name="yellow3/wheel2" class="yellow3/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="yellow3/wheel2" kv="40"/>
    <velocity name="yellow3/wheel3" class="yellow3/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="yellow3/wheel3" kv="40"/>
    <velocity name="yellow3/wheel4" class="yellow3/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="yellow3/wheel4" kv="40"/>
    <motor name="yellow3/kicker" class="yellow3/" ctrlrange="0 400" gear="1" joint="yellow3/kicker"/>
    <velocity name="yellow3/dribbler" class="yellow3/" ctrlrange="-400 400" forcerange="-0.05 0.05" joint="yellow3/dribbler" kv="0.0005"/>
    <velocity name="yellow4/wheel1" class="yellow4/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="yellow4/wheel1" kv="40"/>
    <velocity name="yellow4/wheel2" class="yellow4/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="yellow4/wheel2" kv="40"/>
    <velocity name="yellow4/wheel3" class="yellow4/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="yellow4/wheel3" kv="40"/>
    <velocity name="yellow4/wheel4" class="yellow4/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="yellow4/wheel4" kv="40"/>
    <motor name="yellow4/kicker" class="yellow4/" ctrlrange="0 400" gear="1" joint="yellow4/kicker"/>
    <velocity name="yellow4/dribbler" class="yellow4/" ctrlrange="-400 400" forcerange="-0.05 0.05" joint="yellow4/dribbler" kv="0.0005"/>
    <velocity name="yellow5/wheel1" class="yellow5/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="yellow5/wheel1" kv="40"/>
    <velocity name="yellow5/wheel2" class="yellow5/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="yellow5/wheel2" kv="40"/>
    <velocity name="yellow5/wheel3" class="yellow5/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="yellow5/wheel3" kv="40"/>
    <velocity name="yellow5/wheel4" class="yellow5/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="yellow5/wheel4" kv="40"/>
    <motor name="yellow5/kicker" class="yellow5/" ctrlrange="0 400" gear="1" joint="yellow5/kicker"/>
    <velocity name="yellow5/dribbler" class="yellow5/" ctrlrange="-400 400" forcerange="-0.05 0.05" joint="yellow5/dribbler" kv="0.0005"/>
    <velocity name="blue0/wheel1" class="blue0/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="blue0/wheel1" kv="40"/>
    <velocity name="blue0/wheel2" class="blue0/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="blue0/wheel2" kv="40"/>
    <velocity name="blue0/wheel3" class="blue0/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="blue0/wheel3" kv="40"/>
    <velocity name="blue0/wheel4" class="blue0/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="blue0/wheel4" kv="40"/>
    <motor name="blue0/kicker" class="blue0/" ctrlrange="0 400" gear="1" joint="blue0/kicker"/>
    <velocity name="blue0/dribbler" class="blue0/" ctrlrange="-400 400" forcerange="-0.05 0.05" joint="blue0/dribbler" kv="0.0005"/>
    <velocity name="blue1/wheel1" class="blue1/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="blue1/wheel1" kv="40"/>
    <velocity name="blue1/wheel2" class="blue1/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="blue1/wheel2" kv="40"/>
    <velocity name="blue1/wheel3" class="blue1/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="blue1/wheel3" kv="40"/>
    <velocity name="blue1/wheel4" class="blue1/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="blue1/wheel4" kv="40"/>
    <motor name="blue1/kicker" class="blue1/" ctrlrange="0 400" gear="1" joint="blue1/kicker"/>
    <velocity name="blue1/dribbler" class="blue1/" ctrlrange="-400 400" forcerange="-0.05 0.05" joint="blue1/dribbler" kv="0.0005"/>
    <velocity name="blue2/wheel1" class="blue2/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="blue2/wheel1" kv="40"/>
    <velocity name="blue2/wheel2" class="blue2/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="blue2/wheel2" kv="40"/>
    <velocity name="blue2/wheel3" class="blue2/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="blue2/wheel3" kv="40"/>
    <velocity name="blue2/wheel4" class="blue2/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="blue2/wheel4" kv="40"/>
    <motor name="blue2/kicker" class="blue2/" ctrlrange="0 400" gear="1" joint="blue2/kicker"/>
    <velocity name="blue2/dribbler" class="blue2/" ctrlrange="-400 400" forcerange="-0.05 0.05" joint="blue2/dribbler" kv="0.0005"/>
    <velocity name="blue3/wheel1" class="blue3/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="blue3/wheel1" kv="40"/>
    <velocity name="blue3/wheel2" class="blue3/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="blue3/wheel2" kv="40"/>
    <velocity name="blue3/wheel3" class="blue3/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="blue3/wheel3" kv="40"/>
    <velocity name="blue3/wheel4" class="blue3/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="blue3/wheel4" kv="40"/>
    <motor name="blue3/kicker" class="blue3/" ctrlrange="0 400" gear="1" joint="blue3/kicker"/>
    <velocity name="blue3/dribbler" class="blue3/" ctrlrange="-400 400" forcerange="-0.05 0.05" joint="blue3/dribbler" kv="0.0005"/>
    <velocity name="blue4/wheel1" class="blue4/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="blue4/wheel1" kv="40"/>
    <velocity name="blue4/wheel2" class="blue4/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="blue4/wheel2" kv="40"/>
    <velocity name="blue4/wheel3" class="blue4/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="blue4/wheel3" kv="40"/>
    <velocity name="blue4/wheel4" class="blue4/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="blue4/wheel4" kv="40"/>
    <motor name="blue4/kicker" class="blue4/" ctrlrange="0 400" gear="1" joint="blue4/kicker"/>
    <velocity name="blue4/dribbler" class="blue4/" ctrlrange="-400 400" forcerange="-0.05 0.05" joint="blue4/dribbler" kv="0.0005"/>
    <velocity name="blue5/wheel1" class="blue5/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="blue5/wheel1" kv="40"/>
    <velocity name="blue5/wheel2" class="blue5/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="blue5/wheel2" kv="40"/>
    <velocity name="blue5/wheel3" class="blue5/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="blue5/wheel3" kv="40"/>
    <velocity name="blue5/wheel4" class="blue5/wheel" ctrlrange="-8.4 8.4" forcerange="-5.2974 5.2974" site="blue5/wheel4" kv="40"/>
    <motor name="blue5/kicker" class="blue5/" ctrlrange="0 400" gear="1" joint="blue5/kicker"/>
    <velocity name="blue5/dribbler" class="blue5/" ctrlrange="-400 400" forcerange="-0.05 0.05" joint="blue5/dribbler" kv="0.0005"/>
  </actuator>
  <sensor>
    <contact name="touch_yellow0" geom2="ball" subtree1="yellow0/base" num="1" data="found"/>
    <contact name="touch_yellow1" geom2="ball" subtree1="yellow1/base" num="1" data="found"/>
    <contact name="touch_yellow2" geom2="ball" subtree1="yellow2/base" num="1" data="found"/>
    <contact name="touch_yellow3" geom2="ball" subtree1="yellow3/base" num="1" data="found"/>
    <contact name="touch_yellow4" geom2="ball" subtree1="yellow4/base" num="1" data="found"/>
    <contact name="touch_yellow5" geom2="ball" subtree1="yellow5/base" num="1" data="found"/>
    <contact name="touch_blue0" geom2="ball" subtree1="blue0/base" num="1" data="found"/>
    <contact name="touch_blue1" geom2="ball" subtree1="blue1/base" num="1" data="found"/>
    <contact name="touch_blue2" geom2="ball" subtree1="blue2/base" num="1" data="found"/>
    <contact name="touch_blue3" geom2="ball" subtree1="blue3/base" num="1" data="found"/>
    <contact name="touch_blue4" geom2="ball" subtree1="blue4/base" num="1" data="found"/>
    <contact name="touch_blue5" geom2="ball" subtree1="blue5/base" num="1" data="found"/>
  </sensor>
</mujoco>
